"""The optimal-control reference and delta synthesis (issue #5).

* :mod:`~friwalk_verify.optimal.dubins_line` -- closed-form minimum-length approach to a line;
* :mod:`~friwalk_verify.optimal.approach_length` -- closed-form manoeuvre of the hybrid approach
  automaton (the paper's partition) at a constant approach angle;
* :mod:`~friwalk_verify.optimal.ocp` -- the same optimum by CasADi + IPOPT (direct multiple
  shooting, free final time) on a straight path;
* :mod:`~friwalk_verify.optimal.ocp_curved` -- from a Cartesian pose to a curved path (lines,
  arcs, clothoids of :mod:`friwalk_verify.model.paths`);
* :mod:`~friwalk_verify.optimal.compare` -- hybrid length / optimal length over sampled states;
* :mod:`~friwalk_verify.optimal.synthesis` -- delta synthesis by a linear program (cvxpy).

casadi and cvxpy are imported only inside the modules that need them.
"""
