"""Scenario files: the dataclasses of a study's settings, their YAML loading and their
validation (``scenario``, ``yamlcheck``).

A layer of its own, below both the Drake systems (``fdi_drake.systems``, which build a
scenario's diagram) and the application (``fdi_drake.app``: the command line,
campaigns, calibration): the systems read settings from here and never import the
application.
"""
