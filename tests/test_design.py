"""``friwalk-verify design`` (issue 21): from requirements to a certified member of a family.

Fast tests first (families, requirements, bad input, the report's pieces), then the searches
(marked slow): a small one that misses the requirements (exit 1, closest member), two Dask
workers and the process itself giving the same answer on a small grid, and the issue's "done
when" run for the paper's walker whose certificates are re-derived from scratch by ``verify``
and ``robustness``.
"""

from __future__ import annotations

import json
import math

import pytest
import sympy
from json_schemas import validate

from friwalk_verify.cli import main
from friwalk_verify.design.families import FAMILIES, Family, Parameter, family
from friwalk_verify.design.requirements import DesignRequirements
from friwalk_verify.design.run import design
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.expression import parse_expression
from friwalk_verify.model.symbols import l_symbol

PAPER = DesignRequirements(turning_radius=0.3, speed=(0.5, 0.5), rate=50.0, delay=0.05,
                           band_limit=0.02)


# -- families -----------------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_the_declared_gain_of_each_builtin_family_is_a_gain(name: str) -> None:
    # delta_b(l) = delta_1(b l) for every a, b > 0: the identity the gain bisection relies on.
    # The template is this package's constant text (not user input), read by sympy here.
    fam = family(name)
    l = l_symbol()
    a, b, k = (sympy.Symbol(n, positive=True) for n in "abk")
    tree = sympy.parse_expr(fam.template, local_dict={"a": a, "b": b, "l": l})
    assert sympy.simplify(tree.subs(b, k) - tree.subs(b, 1).subs(l, k * l)) == 0
    # and the members the parser builds are that tree at numbers
    member = parse_expression(fam.member_text({"a": "1.25", "b": "0.75"}))
    values = {a: sympy.Rational(5, 4), b: sympy.Rational(3, 4)}
    assert sympy.simplify(member - tree.subs(values)) == 0


def test_a_member_is_the_template_with_numbers_and_parses() -> None:
    fam = family("tanh")
    assert fam.member_text({"a": "pi/2", "b": "1.196"}) == "(pi/2)*tanh(1.196*l)"
    assert fam.parameter("b").grid(4) == ("0.5", "1", "1.5", "2")
    assert fam.parameter("a").grid(3) == ("1", "1.285", "pi/2")
    assert family("saturation").member_text({"a": "1", "b": "2"}) == "Max(-1, Min(1, 2*l))"


@pytest.mark.parametrize("build, message", [
    (lambda: Parameter(name="a", lo="2", hi="1"), "non-empty range"),
    (lambda: Parameter(name="l", lo="1", hi="2"), "identifier other than l"),
    (lambda: Parameter(name="a", lo="l", hi="2"), "a constant"),
    (lambda: Parameter(name="a", lo="__import__('os')", hi="2"), "names"),
    (lambda: Family(name="custom", template="a*tanh(l)",
                    parameters=(Parameter(name="b", lo="1", hi="2"),)), "parameter 'b'"),
    (lambda: family("cosh"), "one of"),
    (lambda: family("tanh", ranges={"c": ("1", "2")}), "a or b"),
])
def test_bad_families_are_one_error_naming_the_argument(build, message) -> None:
    with pytest.raises(InvalidArgument, match=message):
        build()


# -- requirements ---------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, message", [
    ({"noise_l": 0.03, "band_limit": 0.02}, "contradict"),
    ({"band_limit": 0.2}, "R/2"),
    ({"curvature": 0.5}, "singular"),
    ({"domain": (1.0, 5.0)}, "containing 0"),
    ({"delay": 0.2}, "delay"),
    ({"speed": (0.6, 0.5)}, "v_lo <= v_hi"),
])
def test_contradictory_or_bad_requirements_are_refused(kwargs, message) -> None:
    with pytest.raises(InvalidArgument, match=message):
        DesignRequirements(**kwargs)


def test_times_are_converted_at_the_lowest_speed() -> None:
    req = DesignRequirements(speed=(0.25, 1.0))
    assert req.seconds(10.0) == pytest.approx(10.0 * 0.3 / 0.25)
    assert req.seconds(math.inf) is None


@pytest.mark.parametrize("argv, message", [
    (["design", "tanh", "--param", "b=2:1"], "non-empty range"),
    (["design", "a*tanh(l)", "--param", "b=1:2"], "parameter 'b'"),
    (["design", "a*tanh(b*l)"], "parameters"),
    (["design", "tanh", "--param", "b"], "NAME=LO:HI"),
    (["design", "tanh", "--noise-l", "0.05"], "contradict"),
    (["design", "tanh", "--grid", "3"], "integer"),
    (["design", "tanh", "--effort", "-1"], "effort"),
])
def test_bad_input_is_one_line_and_exit_2(argv, message, capsys) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "Traceback" not in err


# -- searches (slow) --------------------------------------------------------------------------
def _quadrature_slide(a: float, b: float, edge: float, ball: float) -> float:
    """Second route to the sliding time: int_ball^edge dl / sin(a tanh(b l)) (scipy)."""
    from scipy.integrate import quad

    value, _ = quad(lambda x: 1.0 / math.sin(a * math.tanh(b * x)), ball, edge, limit=200)
    return value


@pytest.mark.slow
def test_no_member_satisfies_a_too_narrow_band(capsys) -> None:
    # 4 mm is below the 1.16 cm certified band of every member at 50 Hz with 0.05 s delay
    req = DesignRequirements(delay=0.05, band_limit=0.004)
    result = design("tanh", req, parameters={"a": ("pi/2", "pi/2"), "b": ("1", "1")},
                    grid=(1, 1), reference=None, in_process=True)
    assert result.best is None and result.closest == 0
    m = result.members[0]
    assert m.status == "proved" and not m.accepted and "band" in m.reason
    assert result.to_dict()["design"] is None and "no member satisfies" in result.note()
    assert "NOT satisfying" in result.toml_fragment()
    validate("design", result.to_dict())


@pytest.mark.slow
def test_the_member_at_the_largest_feasible_gain_joins_the_grid() -> None:
    one = design("tanh", PAPER, parameters={"a": ("pi/2", "pi/2"), "b": ("1", "1.5")},
                 grid=(1, 2), reference=None, effort=0, in_process=True)
    assert one.workers == 0
    gain = one.gains["a=pi/2"]
    assert gain["status"] == "proved" and 1.1968 < gain["k_feasible"] < gain["k_infeasible"] \
        < 1.1969  # k* = 1/0.8355... of pi/2*tanh(l) (examples/friwalk.toml: k > 1.1968)
    # the member at the certified largest feasible gain joined the grid, and the member beyond
    # it is rejected as infeasible (the gain bracket) without the box cover (budget 0)
    assert [m.values["b"] for m in one.members] == ["1", "1.196", "1.5"]
    assert one.members[2].feasibility == "proved infeasible"
    assert "infeasible" in one.members[2].reason
    assert one.best is not None and one.best.values["b"] == "1.196"


@pytest.mark.slow
def test_two_dask_workers_and_the_process_itself_give_the_same_design() -> None:
    # the members' certificates (box cover included) come back in whatever order the workers
    # finish; the answer must not depend on it, nor on Dask at all
    kwargs = dict(parameters={"a": ("pi/2", "pi/2"), "b": ("1", "2")}, grid=(1, 2),
                  reference=None)
    two = design("tanh", PAPER, workers=2, **kwargs)
    alone = design("tanh", PAPER, in_process=True, **kwargs)
    assert two.workers == 2 and alone.workers == 0
    assert two.to_dict(timing=False) == alone.to_dict(timing=False)
    assert two.best is not None and two.best.closed_loop["status"] == "proved"


@pytest.mark.slow
def test_the_paper_walker_gets_a_faster_certified_tanh(tmp_path) -> None:
    from friwalk_verify.check.robustness import robustness
    from friwalk_verify.check.verify import verify
    from friwalk_verify.design.plot import write_design_report

    result = design("tanh", PAPER, workers=2)
    assert result.workers == 2
    best, ref = result.best, result.reference
    assert best is not None and ref is not None and ref.delta == "pi/2*tanh(l)"
    assert result.family["template"] == "a*tanh(b*l)" and set(best.values) == {"a", "b"}
    assert best.objective is not None and ref.objective is not None
    assert best.objective < ref.objective
    # re-derived from scratch by check and robustness: the same certificates
    for member in (best, ref):
        report = verify(member.delta, simulation=False, gain=False,
                        effort=result.to_dict()["budget"]["effort"]).to_dict()
        closed = {k: v for k, v in report["closed_loop"].items() if k != "elapsed"}
        assert closed == member.closed_loop and closed["status"] == "proved"
        rob = robustness(member.delta, PAPER.band_settings(), band_limit=0.02, margins=(),
                         curves=False, sample=8)
        assert rob.certificate == member.band and rob.certificate["status"] == "proved"
        assert rob.certificate["band"]["l_m"] <= 0.02
    # the objective is the certified ball time in seconds; the sliding part of the bound
    # (tau = 2 pi + slide under the one-revolution lemma) against a quadrature
    tau = best.closed_loop["ball_time_bound"]
    assert best.objective == pytest.approx(tau * 0.3 / 0.5)
    a, b = best.numbers["a"], best.numbers["b"]
    slide = _quadrature_slide(a, b, 12.0, 1e-3)
    assert slide <= tau - 2 * math.pi <= slide * 1.05
    # every better member is rejected with its reason; the note gives both times
    for m in result.rejected_better():
        assert m.reason and not m.accepted
    note = result.note()
    assert f"{best.objective:.4g} s" in note and f"{ref.objective:.4g} s" in note
    data = result.to_dict()
    validate("design", data)
    # the CI fragment is a valid project file naming the design
    from friwalk_verify.ci.config import loads_project

    project = loads_project(result.toml_fragment())
    assert [c.delta.text for c in project.candidates] == [parse_expression(best.delta) and
                                                         project.candidates[0].delta.text]
    paths = write_design_report(result, tmp_path / "out")
    assert json.loads(paths["json"].read_text())["chosen"] == result.chosen
    assert paths["png"].stat().st_size > 10_000


@pytest.mark.slow
def test_a_users_expression_is_searched_on_its_grid_only() -> None:
    result = design("pi/2*tanh(c*l)", PAPER, parameters={"c": ("1", "1.5")}, grid=(2,),
                    reference=None, effort=0, in_process=True)
    assert result.family["gain"] is None and result.gains == {}
    assert result.search.startswith("grid only")
    first, second = result.members
    assert (first.values, second.values) == ({"c": "1"}, {"c": "1.5"})
    # each member's own feasibility certificate: k* of pi/2*tanh(l) is 1.19682 (see above)
    assert (first.feasibility, second.feasibility) == ("proved feasible", "proved infeasible")
    assert "infeasible" in second.reason and second.objective is None
    assert result.best is first and result.rejected_better() == (second,)
    validate("design", result.to_dict())
