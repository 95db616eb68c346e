"""``hiirs road-profile``: write a seeded random two-track road profile as CSV."""

from __future__ import annotations

import dataclasses

import numpy as np

from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.config.plausible import check_physical
from hiirs.cli.common import check_outputs, load_from_args, road_class, seed
from hiirs.errors import ConfigError
from hiirs.output.guards import check_memory
from hiirs.road import synthesize_two_track
from hiirs.road.synthesis import sample_count

#: bytes per sample of the synthesis (profile arrays, spectrum, FFT work space)
BYTES_PER_SAMPLE = 160

NAME = "road-profile"
HELP = "synthesise a random two-track ISO 8608 road profile (CSV)"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Sum of harmonics k/length with random phases and the ISO 8608 "
                                   "spectrum of the class; coherence between the two tracks from "
                                   "the configuration (or --coherence). Columns: x [m], then one per track [m].")
    p.add_argument("--road-class", required=True, metavar="CLASS", type=road_class, help="ISO 8608 road class, A..H")
    p.add_argument("--length", type=float, default=200.0, help="profile length in m (default 200)")
    p.add_argument("--dx", type=float, default=0.05, help="sample spacing in m (default 0.05)")
    p.add_argument("--seed", type=seed, default=0, help="random seed (default 0)")
    p.add_argument("--n-min", type=float, default=0.01,
                   help="lowest spatial frequency in cycles/m (default 0.01)")
    p.add_argument("--n-max", type=float, default=10.0,
                   help="highest spatial frequency in cycles/m, at most the Nyquist limit 1/(2 dx) "
                        "(default 10; a larger value is an error)")
    p.add_argument("--coherence", choices=("isotropic", "coherent", "independent"), default=None,
                   help="coherence between the two tracks (default: road.coherence of the configuration)")
    p.add_argument("--out", required=True, metavar="CSV", help="CSV file to write ('-': standard output)")


def _check_values(args) -> None:
    """Bounds of --length, --dx, --n-min and --n-max; --length a whole number of --dx; --n-max at
    most the Nyquist limit 1/(2 dx)."""
    check_physical("--length", args.length, "road_length")
    check_physical("--dx", args.dx, "spacing")
    sample_count("--length", args.length, args.dx, "--dx")
    check_physical("--n-min", args.n_min, "spatial_frequency")
    check_physical("--n-max", args.n_max, "spatial_frequency")
    nyquist = 1.0 / (2.0 * args.dx)
    if args.n_max > nyquist:
        raise ConfigError("--n-max", args.n_max, f"at most the Nyquist limit 1/(2 dx) = {nyquist:g} cycles/m of "
                                                 f"--dx {args.dx:g} m (or a smaller --dx)")
    if not args.n_min < args.n_max:
        raise ConfigError("--n-min", args.n_min, f"a spatial frequency below --n-max ({args.n_max:g} cycles/m)")


def run(args) -> int:
    check_outputs(args, "out", stdout=("out",))
    cfg = load_from_args(args)
    _check_values(args)
    n = args.length / args.dx
    check_memory(n * BYTES_PER_SAMPLE, "the profile", "--length", args.length, "a shorter profile or a larger --dx")
    spectrum = road_spectrum(cfg.road, args.road_class)
    coh = coherence_model(cfg.road, args.coherence)
    profile = synthesize_two_track(spectrum, coh, args.length, args.dx, seed=args.seed,
                                   n_band=(args.n_min, args.n_max))
    profile.to_csv(args.out)
    # the tracks are the profile's fields other than the distance x, named by the profile
    tracks = [(fl.name, getattr(profile, fl.name)) for fl in dataclasses.fields(profile) if fl.name != "x"]
    if args.out == "-":
        return 0
    print(f"wrote {args.out}: {profile.x.size} points, RMS "
          + ", ".join(f"{name} {np.sqrt(np.mean(z**2)):.4g} m" for name, z in tracks))
    return 0
