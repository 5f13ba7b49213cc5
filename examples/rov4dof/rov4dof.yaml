# The 4-DOF ROV of this folder with fdi-drake's defaults: only what a first run needs.
# Run from the repository's root with this folder on PYTHONPATH:
#   PYTHONPATH=examples/rov4dof fdi-drake run examples/rov4dof/rov4dof.yaml --out out/rov4dof
# (or `pip install -e examples/rov4dof` and `model: rov4dof`).
model: rov4dof.model:MODEL
duration: 3000.0        # s
isolation: {method: relative, gate: true}   # 29 parameters: no exhaustive search
faults:
  # Thruster 1 (port aft) at half thrust: its column of A (a31 is a structural zero).
  - {time: 1500.0, scale: {a11: 0.5, a21: 0.5, a41: 0.5}}
