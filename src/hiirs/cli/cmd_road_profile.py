"""``hiirs road-profile``: write a seeded random two-track road profile as CSV."""

from __future__ import annotations

import dataclasses

import numpy as np

from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.cli.common import check_outputs, count, load_from_args, road_class
from hiirs.output.guards import check_memory
from hiirs.road import synthesize_two_track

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
    p.add_argument("--seed", type=count, default=0, help="random seed (default 0)")
    p.add_argument("--n-min", type=float, default=0.01,
                   help="lowest spatial frequency in cycles/m (default 0.01)")
    p.add_argument("--n-max", type=float, default=10.0,
                   help="highest spatial frequency in cycles/m, kept below the Nyquist 1/(2 dx) "
                        "(default 10)")
    p.add_argument("--coherence", choices=("isotropic", "coherent", "independent"), default=None,
                   help="coherence between the two tracks (default: road.coherence of the configuration)")
    p.add_argument("--out", required=True, metavar="CSV", help="CSV file to write ('-': standard output)")


def run(args) -> int:
    check_outputs(args, "out", stdout=("out",))
    cfg = load_from_args(args)
    n = args.length / args.dx if args.dx > 0 and args.length > 0 else 0.0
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
