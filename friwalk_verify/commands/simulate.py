"""``friwalk-verify simulate``: one run or a batch of the hybrid controller (straight path).

Single run::

    friwalk-verify simulate (--approach-angle D | --delta EXPR) --l L --theta TH
                            [--approach-rule paper|shortest] [--mode exact|sampled] [--json]
                            [--plot DIR]

Batch::

    friwalk-verify simulate (--approach-angle D | --delta EXPR) --sample N [--seed S]
                            [--domain-l LO HI] [--mode exact|sampled] [--json] [--out FILE]

The JSON lists at most 100 non-converging starts (``counterexample_count`` gives them all);
``--out FILE`` writes every one of them as CSV (``l,theta``).

Both controllers at once need ``--handover DIST`` (approach automaton until ``|l| <= DIST``).
Exit status: 0 if the run (every run of the batch) converged, 1 otherwise, 2 on bad input, 3
when the ``--timeout`` budget ran out.
"""

from __future__ import annotations

import argparse
import json
import sys

DEFAULT_TIMEOUT = 60.0  # seconds

HELP = "simulate the hybrid controller (exact or sampled-data), one run or a batch"

EPILOG = """\
units are normalised: l~ = l/R, theta~ in rad, time tau = v t/R (= arc length, |v| = 1).
switches are counted up to convergence (exact: entering the ball max(|l~|, |theta~|) <= 1e-3;
sampled: entering the band max(|l~|, |theta~|) <= 8 h for good, cut to half the distance of the
nearest off-path equilibrium sin delta(l~*) = 0), or to --max-time for a run that does not
converge; the sampled chattering on the band is the switch rate of the final window, per unit
tau and per second (= per tau * |v|/R).
exit status: 0 every run converged, 1 some run did not, 2 input error, 3 the --timeout
  budget ran out (inconclusive, nothing written)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``simulate`` (normalised units: l = l/R, theta in rad, time = v t/R)."""
    parser.add_argument("--approach-angle", type=float, metavar="D",
                        help="constant approach angle delta in (0, pi): the approach automaton "
                        "(default: none; give this or --delta, or both with --handover)")
    parser.add_argument("--delta", metavar="EXPR",
                        help="approach function delta(l~), e.g. 'pi/2*tanh(l)': the path-following "
                        "law (default: none; grammar: friwalk-verify check --help)")
    parser.add_argument("--approach-rule", choices=("paper", "shortest"), default="paper",
                        help="guard rule of the approach automaton: the paper's partition read "
                        "literally (default) or the shortest Turning-Straight-Controlled plan")
    parser.add_argument("--handover", type=float, metavar="DIST",
                        help="with both controllers: hand over when |l~| <= DIST (default: none)")
    parser.add_argument("--l", type=float,
                        help="initial l~ = l/R, left of the path > 0 (single run; no default)")
    parser.add_argument("--theta", type=float,
                        help="initial heading error theta~ in rad (single run; no default)")
    parser.add_argument("--mode", choices=("exact", "sampled"), default="exact",
                        help="semantics (default: exact)")
    parser.add_argument("--rate", type=float, default=50.0, metavar="HZ",
                        help="sampled mode: controller rate in Hz (default 50)")
    parser.add_argument("--speed", type=float, default=0.5, metavar="V",
                        help="walking speed in m/s, negative = backwards (default 0.5)")
    parser.add_argument("--max-time", type=float, default=None, metavar="T",
                        help="limit on tau, > 0 (default: 200 exact, plus the automaton's "
                        "manoeuvre bound with --approach-angle; 40 + 2 max|l~| sampled)")
    parser.add_argument("--sample", type=int, metavar="N",
                        help="batch of N initial states instead of one (default: one run)")
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="seed of the quasi-random batch states (default 0)")
    parser.add_argument("--domain-l", type=float, nargs=2, default=(-10.0, 10.0),
                        metavar=("LO", "HI"), help="batch range of l~ (default -10 10)")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object (default: a text summary)")
    parser.add_argument("--plot", metavar="DIR",
                        help="single run: write three PNG figures to DIR (default: none)")
    parser.add_argument("--out", metavar="FILE",
                        help="batch: write every non-converging start to FILE (CSV l,theta); "
                        "the JSON lists at most 100 (default: none)")

    parser.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT, metavar="S",
                        help=f"time budget in seconds (default {DEFAULT_TIMEOUT:g}); a run not "
                        "finished by then is inconclusive (exit 3), nothing written")


def emit_json(out: dict) -> None:
    """Print the ``simulate --json`` object (``friwalk-verify schema simulate``) on one line."""
    from friwalk_verify.outcomes import JSON_SCHEMA_VERSION

    print(json.dumps({"schema_version": JSON_SCHEMA_VERSION, **out}, sort_keys=True))


def _batch_text(out: dict) -> str:
    """The human summary of a batch (the JSON has everything)."""
    lines = [f"{out['converged']}/{out['n']} converged ({out['converged_fraction']:.4f}), "
             f"mode {out['mode']}, {out['status']}"]
    if out["time"]["mean"] is None:
        lines.append("time = length: no run converged")
    else:
        lines.append(f"time = length over the converged runs: mean {out['time']['mean']:.6g}, "
                     f"max {out['time']['max']:.6g}")
    lines.append(f"switches to convergence (to the time limit if not converged): mean "
                 f"{out['switches']['mean']:.6g}, max {out['switches']['max']}")
    if "band" in out:
        rate, per_s = out["switch_rate"], out["switch_rate_per_second"]
        lines.append(f"band: |l| <= {out['band']['l']:.3g}, |theta| <= {out['band']['theta']:.3g}"
                     f"; switch rate on the band (final window): mean {rate['mean']:.4g}, max "
                     f"{rate['max']:.4g} per unit tau ({per_s['mean']:.4g}, "
                     f"{per_s['max']:.4g} per s)")
    bad = out["counterexamples"]
    if bad:
        count = out["counterexample_count"]
        shown = ", ".join(f"({a:.6g}, {b:.6g})" for a, b in bad[:5])
        where = (f"all in {out['counterexamples_file']}" if "counterexamples_file" in out
                 else "all with --out FILE" if out["counterexamples_truncated"]
                 else "all in --json")
        lines.append(f"did not converge from {count} initial state(s) (l, theta): {shown}"
                     + (f" ... ({where})" if count > 5 else ""))
    else:
        lines.append("did not converge from: no initial state")
    return "\n".join(lines)


def _chain(names: list[str]) -> str:
    return " -> ".join(names[:12]) + (" ..." if len(names) > 12 else "")


def _single_text(out: dict, end: float, limit: float | None = None) -> str:
    """The human summary of one run; ``end`` is the last simulated time, ``limit`` the run's
    time limit (the JSON's keys and names: ``segments`` are the brakes' actions, ``modes`` the
    controller's states)."""
    from friwalk_verify._format import human

    if out["converged"]:
        head = (f"converged: yes  time = length = {human(out['time'])}  "
                f"switches: {out['switches']}")
    elif out["zeno"]:
        head = (f"converged: no  stopped at tau = {end:.6g} on the event limit: the switches "
                f"accumulate (suspected Zeno behaviour)  switches: {out['switches']}")
    elif out["final"]["l"] is None or out["final"]["theta"] is None:  # NaN: not a number
        head = (f"converged: no  the state became NaN before tau = {end:.6g}: the run reached "
                f"an l~ where delta is not a finite real number (the law is undefined "
                f"there)  switches: {out['switches']}")
    elif limit is not None and end < limit * (1 - 1e-9):  # stopped short of the time limit
        head = (f"converged: no  stopped at tau = {end:.6g}, before the time limit "
                f"{limit:.6g}: the sliding motion ends away from the path (an equilibrium of "
                f"it, or the end of the simulated range of l~)  switches: {out['switches']}")
    else:
        goal = ("the ball max(|l~|, |theta~|) <= 1e-3" if out["mode"] == "exact"
                else "the band's convergence set for good")
        head = (f"converged: no  stopped at the time limit tau = {end:.6g} before entering "
                f"{goal} (a longer --max-time may converge)  switches: {out['switches']}")
    lines = [head, f"segments: {_chain(out['segments'])}", f"modes: {_chain(out['modes'])}"]
    if "SLIDING" in out["modes"]:
        lines.append("  (a SLIDING segment slides on the approach manifold: the brakes "
                     "chatter, GO_STRAIGHT on average)")
    lines.append(f"final: l = {human(out['final']['l'], digits=3)}, "
                 f"theta = {human(out['final']['theta'], digits=3)}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Parse, call :func:`simulate` or :func:`simulate_batch`, print the result."""
    from friwalk_verify._atomic import check_directory_target
    from friwalk_verify.conventions import WalkerParameters
    from friwalk_verify.errors import InvalidArgument
    from friwalk_verify.hybrid.simulation import simulate, simulate_batch

    if args.plot:  # checked before the work, not after it
        check_directory_target("--plot", args.plot)
    params = WalkerParameters(speed=args.speed)
    common = dict(approach_angle=args.approach_angle, delta=args.delta, mode=args.mode,
                  params=params, sample_rate=args.rate, max_time=args.max_time,
                  handover=args.handover, approach_rule=args.approach_rule)
    if args.sample is not None:
        if args.l is not None or args.theta is not None:
            raise InvalidArgument("--sample", args.sample, "either --sample or --l/--theta")
        if args.plot:
            raise InvalidArgument("--plot", args.plot, "a single run (no --sample)")
        out_file = None
        if args.out:
            from friwalk_verify._atomic import check_file_target

            out_file = check_file_target("--out", args.out)  # checked before the work
        batch = simulate_batch(sample=args.sample, seed=args.seed,
                               domain_l=tuple(args.domain_l), **common)
        out = batch.to_dict()
        out["seed"] = args.seed
        out["domain_l"] = list(args.domain_l)
        out["counterexample_trajectories"] = [
            t.to_dict() for t in batch.counterexample_trajectories(limit=3)]
        if args.out:
            _write_counterexamples(out_file, batch.counterexamples)
            out["counterexamples_file"] = args.out
        elif out["counterexamples_truncated"]:
            out["counterexamples_note"] = (
                f"first {len(out['counterexamples'])} of {out['counterexample_count']}; "
                "--out FILE writes them all")
        if args.json:
            emit_json(out)
        else:
            print(_batch_text(out))
        return 0 if out["converged"] == out["n"] else 1
    if args.out:
        raise InvalidArgument("--out", args.out, "a batch (--sample N)")
    if args.l is None or args.theta is None:
        raise InvalidArgument("--l/--theta", (args.l, args.theta),
                              "both --l and --theta (or --sample N)")
    traj = simulate(l=args.l, theta=args.theta, **common)
    out = traj.to_dict()
    if args.plot:
        from friwalk_verify.hybrid.plot import write_simulation_figures
        from friwalk_verify.model.approach_function import check_approach_function

        fn = None if args.delta is None else check_approach_function(args.delta)
        files = write_simulation_figures(traj, args.plot, approach_angle=args.approach_angle,
                                         delta=fn)
        out["plots"] = [str(f) for f in files]
    if args.json:
        emit_json(out)
    else:
        print(_single_text(out, float(traj.ts[-1]), traj.max_time))
        if "band" in out:
            print(f"band: |l| <= {out['band']['l']:.3g}, |theta| <= {out['band']['theta']:.3g}; "
                  f"switch rate on the band (final window) {out['switch_rate']:.3g} per unit "
                  f"tau ({out['switch_rate_per_second']:.3g} per s)")
        for f in out.get("plots", []):
            print(f"wrote {f}")
    sys.stdout.flush()
    return 0 if out["converged"] else 1


def _write_counterexamples(path, states) -> None:
    """Every non-converging start, one ``l,theta`` line each (full float precision)."""
    from friwalk_verify._atomic import write_text

    lines = ["l,theta"] + [f"{float(a)!r},{float(b)!r}" for a, b in states]
    write_text(path, "\n".join(lines) + "\n")
