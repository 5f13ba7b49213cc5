"""The application: YAML scenarios, one run and what it writes, recorded logs, campaigns
(calibration, isolability, Monte Carlo) on their engine, and the fdi-drake command."""
