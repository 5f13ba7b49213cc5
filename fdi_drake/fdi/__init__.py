"""The model-free FDI algorithms in plain numpy, testable without Drake: NS-AID and the
baseline estimators, MB-FD detection, QS-FI isolation, their calibration and metrics."""
