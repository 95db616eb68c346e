"""``hiirs modes``: certified modal analysis (paper Tables 2-3), optionally Figure 6."""

from __future__ import annotations

import sys

from hiirs.cli.common import check_outputs, load_from_args, print_json, region
from hiirs.config import build_system, build_traditional
from hiirs.modal import DEFAULT_MODAL_REGION, modal_analysis

NAME = "modes"
HELP = "natural frequencies, damping ratios and mode shapes with an argument-principle certificate"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Every eigenvalue of the coupled system in the modal region "
                                   f"(Re s in [{DEFAULT_MODAL_REGION.re_min:g}, {DEFAULT_MODAL_REGION.re_max:g}], "
                                   f"Im s in [{DEFAULT_MODAL_REGION.im_min:g}, {DEFAULT_MODAL_REGION.im_max:.4g}] rad/s), "
                                   "counted by the argument principle, plus the real eigenvalues on the "
                                   "negative real axis, counted on thin boxes around it. Exit code 1 if a count is "
                                   "not certified.")
    p.add_argument("--suspension", choices=("hiirs", "traditional"), default="hiirs",
                   help="which car (default hiirs)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--rigorous", action="store_true",
                   help="also prove the count and enclose each eigenvalue in ball arithmetic (python-flint)")
    p.add_argument("--png", metavar="FILE", default=None,
                   help="also write the determinant map with the roots marked (Figure 6)")
    p.add_argument("--region", type=region, default=DEFAULT_MODAL_REGION, metavar="RE_MIN,RE_MAX,IM_MIN,IM_MAX",
                   help="search rectangle of s in 1/s (default: the modal region above)")


def _cx(z: complex, digits: int = 3) -> str:
    return f"{z.real:.{digits}f}{z.imag:+.{digits}f}i"


def _distinct(xs) -> list[str]:
    """Real numbers with 4 decimals, or as many more as tell close neighbours apart."""
    for d in range(4, 16):
        text = [f"{x:.{d}f}" for x in xs]
        if len(set(text)) == len(set(xs)):
            return text
    return [repr(float(x)) for x in xs]


def _table(res) -> str:
    lines = []
    names = res.modes[0].dof_names if res.modes else ()
    head = f"{'mode':<24} {'eigenvalue [1/s]':>20} {'f_n [Hz]':>9} {'zeta':>6}   " + "  ".join(
        f"{n:>15}" for n in names)
    lines.append(head)
    for m in res.modes:
        lines.append(f"{m.label:<24} {_cx(m.eigenvalue):>20} {m.frequency_hz:9.3f} {m.damping_ratio:6.3f}   "
                     + "  ".join(f"{_cx(z, 2):>15}" for z in m.shape))
    for m in res.hydraulic_modes:
        lines.append(f"{'hydraulic':<24} {_cx(m.eigenvalue):>20} {m.frequency_hz:9.3f} {m.damping_ratio:6.3f}")
    c = res.certificate
    lines.append(f"certificate: {'holds' if c.holds else 'DOES NOT HOLD'} - found {c.found} of {c.expected} "
                 f"eigenvalues in the contour{' (moved)' if c.moved else ''}; {c.note} [method {res.method}]")
    if res.real_eigenvalues:
        text = _distinct([r.s for r in res.real_eigenvalues])
        lines.append("real eigenvalues [1/s]: " + ", ".join(t + (" (hydraulic)" if r.kind == "hydraulic" else "")
                                                           for t, r in zip(text, res.real_eigenvalues)))
    rc = res.real_certificate
    if rc is not None:
        lines.append(f"real-axis count: {rc.note} (found {rc.found} of "
                     f"{rc.expected if rc.expected is not None else '?'})")
        if rc.near_axis.size:
            lines.append("complex eigenvalues near the real axis [1/s]: "
                         + ", ".join(_cx(z, 4) for z in rc.near_axis if z.imag > 0))
    if res.singular_points:
        lines.append("excluded singular points [1/s]: " + ", ".join(f"{p.s:.3f} ({p.kind})"
                                                                   for p in res.singular_points))
    for note in res.notes:
        lines.append(f"note: {note}")
    if res.rigorous is not None:
        rg = res.rigorous
        lines.append(f"rigorous: {'PROVEN' if rg.holds else 'NOT PROVEN'} ({rg.seconds:.1f} s, "
                     f"{rg.region.pieces} contour pieces): {rg.note}")
        for e in rg.enclosures + rg.real_enclosures:
            lines.append(f"  |s - ({_cx(e.center, 12)})| <= {e.radius:.2e}: {e.note}")
    return "\n".join(lines)


def _rigorous(system, region):
    """The modes with their ball-arithmetic proof, on two worker processes: the proof's small
    squares there while its contour's count runs here (the same result as in one process)."""
    from hiirs.numerics.parallel import stop_pool, worker_pool

    pool = worker_pool(2, ["hiirs.modal.rigorous"])
    try:
        return modal_analysis(system, region, rigorous=True, executor=pool)
    finally:
        stop_pool(pool)


def run(args) -> int:
    check_outputs(args, "png")
    cfg = load_from_args(args)
    system = build_system(cfg) if args.suspension == "hiirs" else build_traditional(cfg)
    if args.rigorous:
        from hiirs.elements.ball import flint

        try:
            flint()
        except ModuleNotFoundError as exc:
            sys.stderr.write(f"hiirs modes: error: {exc}\n")
            return 2
    res = _rigorous(system, args.region) if args.rigorous else modal_analysis(system, args.region)
    if args.png:
        from hiirs.modal.figure import plot_determinant_map

        plot_determinant_map(system, args.png, analysis=res,
                             title=f"{cfg.name}: {args.suspension}, log10|det| with certified roots")
    if args.json:
        out = res.to_dict()
        out["suspension"] = args.suspension
        out["config"] = cfg.name
        print_json(out)
    else:
        print(_table(res))
        if args.png:
            print(f"wrote {args.png}")
    if not res.holds:
        sys.stderr.write(f"hiirs modes: WARNING: the eigenvalue count is NOT certified: found "
                         f"{res.certificate.found}, expected {res.certificate.expected}: {res.certificate.note}\n")
        return 1
    if res.real_certified is False:
        sys.stderr.write(f"hiirs modes: WARNING: the list of real eigenvalues is NOT certified complete: "
                         f"{res.real_certificate.note}\n")
        return 1
    if res.rigorous is not None and not res.rigorous.holds:
        sys.stderr.write(f"hiirs modes: WARNING: the rigorous certificate is NOT proven: {res.rigorous.note}\n")
        return 1
    return 0
