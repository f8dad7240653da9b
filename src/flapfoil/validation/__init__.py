"""Validation: the models against theory, experiments and the reference solvers, one module each.

- theory: Garrick's (1936) inviscid thrust and efficiency;
- experiments: every fast model against oscillating-foil experiments (`flapfoil validate`'s report);
- stall_loops: the measured dynamic-stall loops;
- finite_span: the 2D models with the lifting line against the UVLM (docs/finite_span.md);
- cfd: the fast models against the OpenFOAM reference set (`flapfoil validate --against cfd`).

Above the models (it runs them through flapfoil.runner), below the CLI and the docs' figure scripts.
"""
