"""Figures a reviewer accepts (issue 23, item 5): formats, titles in words, axes that fit."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from friwalk_verify import cli, outcomes


@pytest.fixture(scope="module")
def paper_report():
    from friwalk_verify.check.verify import verify

    return verify("pi/2*tanh(l)", simulation=False)


@pytest.mark.parametrize(("fmt", "magic"), [("pdf", b"%PDF"), ("svg", b"<?xml")])
def test_report_figures_in_each_format_the_same_bytes_twice(
    fmt: str, magic: bytes, paper_report, tmp_path: Path,
) -> None:
    from friwalk_verify.check.plot import write_report

    a = write_report(paper_report, tmp_path / "a", format=fmt)
    b = write_report(paper_report, tmp_path / "b", format=fmt)
    assert sorted(a) == ["delta", "phase_portrait", "turn_demand"]
    for name, path in a.items():
        assert path.name == f"{name}.{fmt}" and path.read_bytes().startswith(magic)
        assert path.read_bytes() == b[name].read_bytes()  # no date, no random ids
    md = (tmp_path / "a" / "check.md").read_text()
    assert f"(delta.{fmt})" in md and ".png" not in md
    assert not list((tmp_path / "a").glob("*.png"))


def test_check_format_needs_report_and_names_the_formats(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert cli.main(["check", "pi/2*tanh(l)", "--format", "svg"]) == outcomes.EXIT_INPUT_ERROR
    assert "--format='svg': expected --report DIR as well" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        cli.main(["check", "pi/2*tanh(l)", "--report", "r", "--format", "gif"])
    assert exc.value.code == outcomes.EXIT_INPUT_ERROR
    assert "choose from 'png', 'pdf', 'svg'" in capsys.readouterr().err


def test_titles_name_the_delta_and_the_outcome_in_words(paper_report) -> None:
    from matplotlib.figure import Figure

    from friwalk_verify.check.plot import plot_delta, plot_report_phase_portrait, plot_turn_demand
    from friwalk_verify.check.verify import check_curves

    curves = check_curves(paper_report)
    delta = r"$\delta(\tilde{l}) = \frac{\pi \tanh{\left(\tilde{l} \right)}}{2}$"
    titles = [plot(paper_report, curves, ax=Figure().subplots()).get_title()
              for plot in (plot_delta, plot_turn_demand)]
    titles.append(plot_report_phase_portrait(paper_report, curves, None, Figure().subplots())
                  .get_title())
    assert all(delta in t for t in titles), titles
    assert titles[0].endswith("verdict verified: convergence proved")
    # 0.836 is the certified bound 0.835546 to three decimals (check's table prints it)
    assert titles[1].endswith(r"feasible: $\max|u_{eq}| \leq 0.836$ (certified)")
    assert ": verified: convergence proved\n" in titles[2]


def test_an_infeasible_refuted_design_says_so_in_its_titles() -> None:
    from matplotlib.figure import Figure

    from friwalk_verify.check.plot import plot_turn_demand, verdict_words
    from friwalk_verify.check.verify import check_curves, verify

    report = verify("-pi/2*tanh(l)", simulation=False, gain=False)
    assert verdict_words(report) == "refuted: convergence refuted"
    steep = verify("pi/2*tanh(2*l)", simulation=False, gain=False)
    title = plot_turn_demand(steep, check_curves(steep), Figure().subplots()).get_title()
    assert title.endswith(r"infeasible on 2 intervals of $\tilde l$ (certified)")


def test_the_phase_portrait_fits_its_starts_not_the_whole_domain(paper_report) -> None:
    from matplotlib.figure import Figure

    from friwalk_verify.check.plot import phase_limits, plot_report_phase_portrait
    from friwalk_verify.check.verify import check_curves, check_phase_trajectories

    trajectories = check_phase_trajectories(paper_report)
    assert trajectories, "the report's phase portrait simulates its starts"
    ls = np.concatenate([np.asarray(t)[:, 0] for t in trajectories])
    lo, hi = phase_limits(paper_report, trajectories)
    assert lo <= ls.min() and ls.max() <= hi  # every point in view
    assert -10 < lo and hi < 10  # the domain is [-10, 10]; the starts are not spread over it
    assert hi - lo <= 1.2 * max(ls.max() - ls.min(), 2.0) + 1e-9  # a margin, not more
    ax = plot_report_phase_portrait(paper_report, check_curves(paper_report), trajectories,
                             Figure().subplots())
    assert ax.get_xlim() == pytest.approx((lo, hi))
    # no trajectories: the domain; undecided boxes beyond the starts widen the view
    assert phase_limits(paper_report, None) == (-10.0, 10.0)


def test_the_simulate_plane_plot_says_the_outcome_in_words() -> None:
    from matplotlib.figure import Figure

    from friwalk_verify.hybrid.plot import plot_plane
    from friwalk_verify.hybrid.simulation import simulate

    done = simulate(approach_angle=np.pi / 3, l=4.0, theta=2.0)
    title = plot_plane(done, Figure().subplots()).get_title()
    assert "True" not in title and "converged, length 7.267" in title  # 7.26676: simulate
    stopped = simulate(delta="pi/2*tanh(l)", l=4.0, theta=2.0, max_time=0.5)
    title = plot_plane(stopped, Figure().subplots()).get_title()
    assert r"did not converge by $\tau$ = 0.5" in title


def test_sweep_labels_are_mathematics_with_units() -> None:
    from matplotlib.figure import Figure

    from friwalk_verify.sweep.config import loads_sweep
    from friwalk_verify.sweep.engine import execute
    from friwalk_verify.sweep.plot import plot_sweep

    config = loads_sweep('delta = "pi/2*tanh(k*l)"\n[parameters]\nk = [0.5, 1.5]\n'
                         "[controller]\nrate = 20.0\n[states]\ncount = 6\nblock = 6\n"
                         "seed = 3\n")
    axes = plot_sweep(execute(config, client=None), Figure().subplots(1, 3))
    labels = [a.get_ylabel() for a in axes]
    assert labels[1] == r"$\max|u_{eq}|$ (sampled)"
    assert labels[2] == r"band: $\max|\tilde\theta|$ (rad, solid), $\max|\tilde l|$ ($l/R$, dashed)"
    assert all("theta" not in label.replace(r"\tilde\theta", "") for label in labels)
    assert axes[0].get_title(loc="left") == r"$\delta(\tilde l)$ = pi/2*tanh(k*l)"
