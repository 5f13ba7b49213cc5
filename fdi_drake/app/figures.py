"""Figures in the spirit of the paper's Figs. 2-4, from a run's logs (lines decimated to at
most 20 000 points each, so a day-long run plots in bounded memory)."""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.ticker import MaxNLocator

from ..fdi.detection import DETECTION_FIELDS
from ..fdi.isolation import UNEXPLAINED
from .logstore import decimated, distinct_rows

FIGURES = ("velocity_errors.png", "parameter_estimates.png", "isolation_flags.png")

#: The unit of a velocity (generalised: linear and angular channels) and of its errors.
VELOCITY_UNIT = "m/s, rad/s"


def _fault_lines(ax, scenario):
    for fault in scenario.faults:
        ax.axvline(fault.time, color="k", ls=":", lw=0.8)


def figure_velocity_errors(scenario, logs):
    """Fig. 2: dv = vhat - v, dv_nominal = vnom - v, and both fault signals vs thresholds."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True, constrained_layout=True)
    t, dv = decimated(logs, "dv")
    _, dv_nom = decimated(logs, "dv_nominal")
    labels = [label.replace("_", " ") for label in scenario.vehicle().v_labels]
    for ax, data, title in ((axes[0], dv, r"$\Delta v = \hat v - v$ (NS-AID)"),
                            (axes[1], dv_nom, r"$\Delta v_{\theta^*} = v_{\theta^*} - v$ "
                                              "(nominal model)")):
        for j, label in enumerate(labels):
            ax.plot(t, data[:, j], lw=0.6, label=label)
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(f"velocity error ({VELOCITY_UNIT})")
        _fault_lines(ax, scenario)
    axes[0].legend(loc="upper right", fontsize=8, ncol=min(len(labels), 6))
    ts, signals = decimated(logs, "fault_signals")
    d = scenario.detection
    ax = axes[2]
    labels = (r"$\|\Delta v\|$", r"$\|\Delta v_{\theta^*}\|$")
    if d.statistic != "instantaneous":  # the statistic of the normalised residuals
        labels = tuple(f"{d.statistic} of {label}" for label in labels)
    ax.semilogy(ts, np.maximum(signals[:, 0], 1e-12), lw=0.6, label=labels[0])
    ax.semilogy(ts, np.maximum(signals[:, 1], 1e-12), lw=0.6, label=labels[1])
    ax.axhline(d.velocity_error_threshold, color="C0", ls="--", lw=0.8)
    ax.axhline(d.nominal_error_threshold, color="C1", ls="--", lw=0.8)
    ax.axvspan(0, d.arm_time, color="0.9", zorder=-1, label="not armed")
    _, det = logs["detection"]
    for field, color in (("velocity_onset_time", "C0"), ("nominal_onset_time", "C1")):
        col = det[:, DETECTION_FIELDS.index(field)]
        for onset in np.unique(col[np.isfinite(col)]):
            ax.axvline(onset, color=color, lw=1.2, alpha=0.7)
    _fault_lines(ax, scenario)
    ax.set_ylim(1e-6, None)
    # The paper's norms keep the velocity's units; rms and cusum run on residuals divided
    # by each channel's noise level (fdi.detection): numbers without a unit.
    ax.set_ylabel(f"fault signal ({VELOCITY_UNIT})" if d.statistic == "instantaneous"
                  else "fault signal (normalised, no unit)")
    ax.set_xlabel("time (s)")
    ax.set_title("MB-FD signals, thresholds (dashed) and detection onsets (solid)", fontsize=10)
    ax.legend(loc="lower right", fontsize=8, ncol=3)
    return fig


#: Blocks with more parameters than this are drawn in parts (a 6-DOF model's mass matrix,
#: 21 entries, and actuator matrix, 48): one legend of 48 entries hides its panel.
MAX_PER_PANEL = 12


def _parameter_panels(model):
    """[(title, parameter indices, split)]: each block, or its parts of at most
    MAX_PER_PANEL consecutive parameters (split True) when it is larger."""
    panels = []
    for block in model.blocks:
        title = block.description.split(" (")[0]
        size = block.stop - block.start
        if size <= MAX_PER_PANEL:
            panels.append((title, range(block.start, block.stop), False))
            continue
        parts = -(-size // MAX_PER_PANEL)
        bounds = np.linspace(block.start, block.stop, parts + 1).round().astype(int)
        for lo, hi in zip(bounds[:-1], bounds[1:]):
            names = model.parameter_names
            panels.append((f"{title}: {names[lo]}-{names[hi - 1]}", range(lo, hi), True))
    return panels


def figure_parameter_estimates(scenario, logs):
    """Fig. 3: theta_hat scaled onto the initial true parameters, with the truth (for a
    recorded log, which has no truth: scaled onto the nominal, with the nominal)."""
    recorded = "theta_pa" not in logs
    reference = scenario.theta_nominal() if recorded else scenario.theta_true()

    def scaled_onto_reference(theta_hat):
        # Least-squares scale c(t) with c theta_hat ~ theta_true(0): the estimate is only
        # defined up to scale (eq. (4)).
        c = (theta_hat @ reference) / np.maximum(np.einsum("ij,ij->i", theta_hat, theta_hat),
                                                 1e-300)
        return theta_hat * c[:, None]

    t, scaled = decimated(logs, "theta_hat", transform=scaled_onto_reference)
    if recorded:
        theta_true = np.broadcast_to(reference, (len(t), len(reference)))
    else:
        _, theta_true = decimated(logs, "theta_pa")
        theta_true = scenario.vehicle().from_plant_parameters(theta_true)
    model = scenario.vehicle()
    panels = _parameter_panels(model)
    rows = (len(panels) + 1) // 2  # one panel per parameter block (or part), two columns
    fig, axes = plt.subplots(rows, 2, figsize=(10, 8 * rows / 3), sharex=True,
                             constrained_layout=True, squeeze=False)
    for ax in axes.T.ravel()[len(panels):]:
        ax.set_visible(False)
    for ax, (title, indices, split) in zip(axes.T.ravel(), panels):
        for i in indices:
            if split and reference[i] == 0.0:  # a part of a large block: zeros in grey
                ax.plot(t, scaled[:, i], lw=0.5, color="0.6")
                continue
            line, = ax.plot(t, scaled[:, i], lw=0.8, label=model.parameter_names[i])
            ax.plot(t, theta_true[:, i], lw=0.8, ls="--", color=line.get_color())
        ax.set_title(title + (" (grey: entries whose truth is 0)" if split else ""),
                     fontsize=10 if not split else 9)
        ax.legend(fontsize=6, ncol=3 if not split else 4, loc="best")
        _fault_lines(ax, scenario)
    for ax in axes.T.ravel()[:len(panels)]:  # scaled onto theta: each parameter's own unit
        ax.set_ylabel("value (per-parameter unit)", fontsize=8)
    for column in axes.T:  # the lowest panel shown (a column may end with a hidden one)
        lowest = [ax for ax in column if ax.get_visible()][-1]
        lowest.set_xlabel("time (s)")
        lowest.tick_params(labelbottom=True)
    fig.suptitle("normalised parameter estimates (solid) and "
                 f"{'nominal' if recorded else 'true'} parameters (dashed)", fontsize=11)
    return fig


def figure_isolation_flags(scenario, logs):
    """Fig. 4: the isolator's flags per parameter and evaluation."""
    _, report = distinct_rows(logs, "isolation")  # one row per evaluation
    times = report[:, 0]
    names = scenario.vehicle().parameter_names
    flags = report[:, 2:].T if len(report) else np.full((len(names), 1), -1.0)
    k_max = max(int(scenario.isolation.k_max), 1)
    colors = ["0.8", "white"] + [plt.cm.Reds(0.35 + 0.6 * j / k_max) for j in range(1, k_max + 1)]
    cmap = ListedColormap(colors)
    norm = BoundaryNorm(np.arange(-1.5, k_max + 1.5), cmap.N)
    parts = distinct_rows(logs, "components")[1] if "components" in logs else None
    rows = [5, 1] if parts is None else [5, 1.3, 1]
    fig, axes = plt.subplots(len(rows), 1, figsize=(9, 8 + (parts is not None)), sharex=True,
                             constrained_layout=True, gridspec_kw={"height_ratios": rows})
    ax, ax_k = axes[0], axes[-1]
    period = scenario.isolation.period
    extent = (times[0] - period / 2 if len(times) else 0, times[-1] + period / 2 if len(times)
              else scenario.duration, len(names) - 0.5, -0.5)
    image = ax.imshow(flags, aspect="auto", interpolation="nearest", cmap=cmap, norm=norm,
                      extent=extent)
    ax.set_yticks(range(len(names)), names, fontsize=6)
    ax.set_ylabel("parameter")
    for block in scenario.vehicle().blocks[1:]:  # thin lines between the gain blocks
        ax.axhline(block.start - 0.5, color="0.55", lw=0.5)
    ax.set_title(f"QS-FI flags ({scenario.isolation.method}): grey undecided or unexplained, "
                 "white healthy, "
                 "red member of a k-parameter fault", fontsize=10)
    bar = fig.colorbar(image, ax=ax, ticks=range(-1, k_max + 1), fraction=0.03)
    bar.ax.set_yticklabels(["undecided", "healthy"] + [f"k={j}" for j in range(1, k_max + 1)],
                           fontsize=7)
    _fault_lines(ax, scenario)
    if parts is not None:
        _component_flags(axes[1], scenario, parts, extent[:2])
    k = report[:, 1] if len(report) else np.array([])
    ax_k.step(times, np.where(k < 0, np.nan, k), where="mid", color="C3")
    undecided = k == -1
    ax_k.plot(times[undecided], np.zeros(np.count_nonzero(undecided)) - 0.5, "|",
              color="0.5", label="undecided")
    unexplained = k == UNEXPLAINED  # a detected fault that no fault set explains
    ax_k.plot(times[unexplained], np.zeros(np.count_nonzero(unexplained)) - 0.5, "|",
              color="C1", label="unexplained")
    ax_k.set_title("k: parameters in the fault set; marks under 0: no k (grey undecided, "
                   "orange unexplained)", fontsize=9)
    ax_k.set_ylabel("k (count)")
    ax_k.set_xlabel("time (s)")
    ax_k.set_ylim(-1, k_max + 0.5)
    ax_k.set_yticks([int(j) for j in MaxNLocator(nbins=5, integer=True).tick_values(0, k_max)
                     if 0 <= j <= k_max])
    _fault_lines(ax_k, scenario)
    return fig


def _component_flags(ax, scenario, parts, x_extent):
    """The isolator's component report (``fdi_drake.fdi.components``): which parts of the
    vehicle each evaluation names."""
    names = scenario.vehicle().component_names
    named = (parts[:, 2:].T > 0) * 1.0 + (parts[:, 2:].T == 0) * 0.5 if len(parts) else \
        np.zeros((len(names), 1))
    ax.imshow(named, aspect="auto", interpolation="nearest",
              cmap=ListedColormap(["0.8", "white", plt.cm.Reds(0.85)]),
              norm=BoundaryNorm([-0.25, 0.25, 0.75, 1.25], 3),
              extent=(*x_extent, len(names) - 0.5, -0.5))
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.set_ylabel("component")
    ax.set_title("by component: red named (changed), white healthy, grey undecided or "
                 "unexplained", fontsize=9)
    _fault_lines(ax, scenario)


def save_figures(scenario, logs, out_dir, dpi=150):
    """Write the three figures as PNG into out_dir."""
    makers = (figure_velocity_errors, figure_parameter_estimates, figure_isolation_flags)
    for name, make in zip(FIGURES, makers):
        fig = make(scenario, logs)
        fig.savefig(out_dir / name, dpi=dpi)
        plt.close(fig)
