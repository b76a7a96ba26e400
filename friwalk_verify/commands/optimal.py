"""``friwalk-verify optimal``: the minimum-length approach to a straight path (CasADi + IPOPT)."""

from __future__ import annotations

import argparse
import json

HELP = "minimum-length approach to a straight path: IPOPT solve checked against the closed form"

EPILOG = """\
give --l and --theta (one state), --sample N (a seeded batch) or --pose X Y THETA (curved path).
units are normalised: l~ = l/R, theta~ in rad, lengths in units of R.
exit status: 0 agrees with the closed form, 1 refuted, 2 input error, 3 solver failure or
  disagreement (reported with IPOPT's status, never as an answer)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options: one state (``--l``, ``--theta``) or a seeded batch (``--sample``, ``--seed``)."""
    parser.add_argument("--l", type=float,
                        help="initial l~ = l/R, left of the path > 0 (no default)")
    parser.add_argument("--theta", type=float,
                        help="initial heading error theta~ in rad (no default)")
    parser.add_argument("--sample", type=int, metavar="N",
                        help="solve N seeded states instead (default: one state)")
    parser.add_argument("--seed", type=int, default=0, help="seed of --sample (default 0)")
    parser.add_argument("--l-range", type=float, nargs=2, default=(0.0, 4.0), metavar=("LO", "HI"),
                        help="|l~| range of --sample (default 0 4; random side)")
    parser.add_argument("--multistart", action="store_true",
                        help="with --sample: also start from other extremals, the hybrid "
                        "pi/3 path and a cold guess, and report local optima (default: off)")
    parser.add_argument("--cold", action="store_true",
                        help="single state: start from a straight-line guess (default: warm start "
                        "from the closed form)")
    parser.add_argument("--pose", type=float, nargs=3, metavar=("X", "Y", "THETA"),
                        help="curved path instead: start pose (m, m, rad) to the canned "
                        "generic path of the paper's example (friwalk_verify.model.paths; "
                        "default: a straight path)")
    parser.add_argument("--json", action="store_true", help="print JSON (default: text)")


def run(args: argparse.Namespace) -> int:
    """Solve, compare with the closed form, print; exit 0 agree, 1 refuted, 3 no answer."""
    from friwalk_verify.errors import InvalidArgument
    from friwalk_verify.outcomes import EXIT_INCONCLUSIVE, EXIT_OK, EXIT_REFUTED

    if args.pose is not None:
        if args.l is not None or args.theta is not None or args.sample is not None:
            raise InvalidArgument("--pose", tuple(args.pose),
                                  "either --pose or --l/--theta or --sample")
        from friwalk_verify.model.paths import generic_path
        from friwalk_verify.optimal.ocp_curved import solve_curved_approach_ocp

        curved = solve_curved_approach_ocp(generic_path(), tuple(args.pose))
        out = curved.to_dict()
        if args.json:
            print(json.dumps(out, indent=2, sort_keys=True))
        else:
            length = "none (failed)" if curved.length is None else f"{curved.length:.9f}"
            print(f"status: {curved.status}  (IPOPT {curved.return_status}, "
                  f"{curved.iterations} iterations)")
            print(f"projected start (s~, l~, theta~): {tuple(round(v, 6) for v in curved.start)}")
            print(f"OCP length (normalised): {length}")
        return EXIT_OK if curved.success else EXIT_INCONCLUSIVE

    if args.sample is not None:
        if args.l is not None or args.theta is not None:
            raise InvalidArgument("--sample", args.sample, "either --sample or --l/--theta")
        from friwalk_verify.model.sampling import sample_initial_states
        from friwalk_verify.optimal.ocp_check import ocp_cross_check

        states = sample_initial_states(args.sample, seed=args.seed,
                                   domain_l=tuple(args.l_range), design="two_sided")
        check = ocp_cross_check(states, multistart=args.multistart)
        out = {"seed": args.seed, **check.to_dict()}
        if args.json:
            print(json.dumps(out, indent=2, sort_keys=True))
        else:
            print(f"{out['n_states']} states (seed {args.seed}): {out['converged']} converged, "
                  f"max relative error vs closed form {out['max_relative_error']:.3g}, "
                  f"median IPOPT iterations {out['median_iterations']:g}")
            print(f"local optima (other starts): {len(out['local_optima'])}; "
                  f"failed solves: {len(out['failures'])}; "
                  f"below closed form: {len(out['below_closed_form'])}")
            print(f"{out['outcome']['status']}: {out['outcome']['detail']}")
        status = check.outcome.status.value
        return {"sampled evidence": EXIT_OK, "refuted": EXIT_REFUTED}.get(status, EXIT_INCONCLUSIVE)

    if args.l is None or args.theta is None:
        raise InvalidArgument("--l/--theta", (args.l, args.theta), "both, or --sample N")
    from friwalk_verify.optimal.dubins_line import dubins_to_line
    from friwalk_verify.optimal.ocp import solve_approach_ocp
    from friwalk_verify.optimal.ocp_check import OCP_TOLERANCE

    closed = dubins_to_line(args.l, args.theta)
    res = solve_approach_ocp(args.l, args.theta, warm_start="cold" if args.cold else "dubins")
    out = res.to_dict()
    out["closed_form"] = {"length": closed.length, "word": closed.word,
                          "durations": list(closed.durations)}
    rel = None if res.length is None else (res.length - closed.length) / max(closed.length, 1e-12)
    out["relative_difference"] = rel
    if args.json:
        print(json.dumps(out, indent=2, sort_keys=True))
    else:
        length = "none (failed)" if res.length is None else f"{res.length:.9f}"
        print(f"status: {res.status}  (IPOPT {res.return_status}, {res.iterations} iterations)")
        print(f"OCP length:         {length}")
        print(f"closed-form length: {closed.length:.9f}  ({closed.word or 'on the path'})")
        if rel is not None:
            print(f"relative difference: {rel:.3g}")
    if rel is None:
        return EXIT_INCONCLUSIVE
    if rel < -OCP_TOLERANCE:
        return EXIT_REFUTED
    return EXIT_OK if rel <= OCP_TOLERANCE else EXIT_INCONCLUSIVE
