"""Interval certificates with python-flint ``arb``.

* :mod:`.interval_arithmetic`: intervals with exact arb endpoints and their operations;
* :mod:`.interval`: enclosures of sympy trees (natural extension ∩ mean-value form), including
  ``Abs``, ``sign``, ``Min``, ``Max`` and their piecewise derivatives;
* :mod:`.branch_and_bound`: certified maxima, sign certificates;
* :mod:`.level_set`: where a certified objective exceeds a level (infeasible intervals);
* :mod:`.counterexample`: independent (sympy ``evalf``) confirmation of every counterexample;
* :mod:`.sides`: the two sides of the origin, l = ±t with t > 0;
* :mod:`.origin`: the sign next to the origin from the leading Taylor term;
* :mod:`.claims`: sign claims side by side, as outcomes;
* :mod:`.hypotheses`: the hypotheses of ``th:StabProof`` (corrected and printed readings);
* :mod:`.feasibility`: the turn demand against the turning limit;
* :mod:`.gain`: the largest feasible gain of the family ``delta(k l)``;
* :mod:`.lyapunov`: ``dV/dtau < 0`` on the manifold and the Controlled branches.
"""
