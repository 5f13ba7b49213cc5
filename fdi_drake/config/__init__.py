"""Scenario files: the dataclasses of a study's settings, their YAML loading and their
validation. ``scenario`` is where their names are imported from; the code is in
``sections`` (the section dataclasses), ``schema`` (``Scenario`` and its per-model
schema), ``validation`` (``ScenarioError``, ``validate``), ``scenario_yaml`` (loading
and writing) and ``yamlcheck`` (generic YAML checking).

A layer of its own, below both the Drake systems (``fdi_drake.systems``, which build a
scenario's diagram) and the application (``fdi_drake.app``: the command line,
campaigns, calibration): the systems read settings from here and never import the
application.
"""
