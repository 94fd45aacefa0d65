"""Synthetic records of known truth for the tests, the score tables and the example
measurements: not part of the installed package (the workflow never reads them).

- :mod:`.synthetic`: rig and line-test records from the project's own models, an effect of
  the library (or one outside it) hidden in them, and their experiment files;
- :mod:`.rig_generator`: free decays of a head-suspension rig written apart from the
  workflow (its own integrator), with sensor dynamics;
- :mod:`.driven_generator`: driven records of a one-degree-of-freedom mechanism with exact
  Coulomb sticking (an event-located reference integration).

Scripts in ``scripts/`` import them as ``generators.*`` (their folder is on the path when
run as ``python scripts/NAME.py``); the tests and benchmarks put ``scripts/`` on the path
(``pythonpath`` in pyproject's pytest options).
"""
