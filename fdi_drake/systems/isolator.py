"""The QS-FI isolator as a Drake system."""

import copy
import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from ..fdi.components import component_result, membership
from ..fdi.detection import DETECTION_FIELDS
from ..fdi.isolation import IsolationResult
from ..fdi.isolation_report import (
    component_minimums,
    component_naming,
    evaluate_with_history,
    history_length,
    persistence_samples,
    persistent,
    scale_blocks,
)
from ._events import declare_one_shot_update


class QsFiIsolator(LeafSystem):
    """Quotient-space fault isolation (Algorithms 1-2, corrected per the notes), run as a
    periodic discrete update on theta_hat against the nominal theta*.

    `settings` is a scenario's isolation section (``fdi_drake.config.scenario.Isolation``:
    method, eps, k_max, period, gate...). The nominal is `theta_nominal`, or with
    `latch_time` theta_hat latched then (until then every report is undecided) except
    where `theta_nominal` (if given) is 0: those are structural zeros (a thruster that
    makes no sideways force), kept at 0 and judged by their absolute floors, not tiny
    estimated values judged relatively. With `gate`, a report is made only while the
    estimator is settled (``fdi_drake.fdi.settling``), else it is undecided. "No fault" while a
    detection alarm is on is reported as unexplained (k = -2).

    Input ports: ``theta_hat`` (p, the model's parameters); ``detection`` (from
    NominalModelDetector: read by the gate and for the alarms).
    Output ports: ``flags`` (p: -1 undecided, 0 healthy, k member of a k-fault); ``k``
    (1: -1 undecided, -2 unexplained); ``report`` = [evaluation time, k, flags] (2 + p,
    for logging); ``component_report`` = the same over the model's components (2 + its
    number of components: which parts changed, ``fdi_drake.fdi.components``, with its own
    persistence); ``theta_nominal`` (p; NaN until latched).
    Discrete state: the reports; the nominal; the recent estimates (the gate compares with
    them; ``average_window`` averages over them); with ``persistence`` > 1, the recent
    evaluations' own results (a result is reported once that many agree).
    """

    def __init__(self, model, theta_nominal, settings, latch_time=None):
        super().__init__()
        self.model = model
        p = self._p = model.num_parameters
        if theta_nominal is None and latch_time is None:
            raise ValueError("QsFiIsolator needs theta_nominal or latch_time")
        self.settings = copy.copy(settings)  # later edits of the scenario don't reach it
        self._scale_blocks = scale_blocks(self.settings, model)  # None: one scale
        self._theta_hat = self.DeclareVectorInputPort("theta_hat", p)
        self._detection = self.DeclareVectorInputPort("detection", len(DETECTION_FIELDS))

        report0 = np.concatenate([[math.nan, -1.0], np.full(p, -1.0)])
        self._report = self.DeclareDiscreteState(report0)
        self._member = membership(model.component_list, model.index)
        self._nc = len(model.component_list)
        self._least = component_minimums(self.settings, model)
        self._naming = component_naming(self.settings, model)
        self._component_report = self.DeclareDiscreteState(
            np.concatenate([[math.nan, -1.0], np.full(self._nc, -1.0)]))
        # 1 where the latched nominal takes theta_hat, 0 at the given nominal's zeros
        self._latched_entries = (np.ones(p) if theta_nominal is None
                                 else (np.asarray(theta_nominal, dtype=float) != 0.0) * 1.0)
        nominal0 = (np.full(p, math.nan) if latch_time is not None
                    else np.asarray(theta_nominal, dtype=float))
        self._nominal = self.DeclareDiscreteState(nominal0)
        # The gate compares theta_hat now with theta_hat one window ago (and the
        # averaging uses the last few): keep the last evaluations' estimates, oldest first.
        self._history = self.DeclareDiscreteState(
            np.full(history_length(settings) * p, math.nan))
        # With persistence, the last evaluations' own results [k, flags] (k NaN: none yet).
        self._recent = None
        if persistence_samples(settings) > 1:
            self._recent = self.DeclareDiscreteState(np.full(
                (persistence_samples(settings) - 1) * (1 + p), math.nan))
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=settings.period, offset_sec=settings.period, update=self._evaluate)
        if latch_time is not None:
            declare_one_shot_update(self, latch_time, self._latch)

        discrete = {self.xd_ticket()}
        self.DeclareVectorOutputPort("flags", p, self._calc_flags,
                                     prerequisites_of_calc=discrete)
        self.DeclareVectorOutputPort("k", 1, self._calc_k, prerequisites_of_calc=discrete)
        # The logged ports are the discrete state itself, computed in C++.
        self.DeclareStateOutputPort("report", self._report)
        self.DeclareStateOutputPort("component_report", self._component_report)
        self.DeclareStateOutputPort("theta_nominal", self._nominal)

    def _latch(self, context, discrete_state):
        discrete_state.get_mutable_vector(self._nominal).SetFromVector(
            self._latched_entries * self._theta_hat.Eval(context))

    def _evaluate(self, context, discrete_state):
        theta_hat = np.array(self._theta_hat.Eval(context))
        history = context.get_discrete_state(self._history).CopyToVector().reshape(
            -1, self._p)
        discrete_state.get_mutable_vector(self._history).SetFromVector(
            np.concatenate([history[1:].ravel(), theta_hat]))
        t = context.get_time()
        result = evaluate_with_history(
            self.settings, t, theta_hat, context.get_discrete_state(self._nominal).CopyToVector(),
            history, self._detection.Eval(context), self.model.index, self._scale_blocks)
        parts = component_result(result, self._member, self._nc, self._least, self._naming)
        if self._recent is not None:
            rows = context.get_discrete_state(self._recent).CopyToVector().reshape(
                -1, 1 + self._p)
            previous = [IsolationResult(row[1:], None if row[0] == -1 else int(row[0]))
                        for row in rows if not np.isnan(row[0])]
            k_raw = -1.0 if result.k is None else float(result.k)
            discrete_state.get_mutable_vector(self._recent).SetFromVector(
                np.concatenate([rows[1:].ravel(), [k_raw], result.flags]))
            result = persistent(self.settings, result, previous)
            parts = persistent(self.settings, parts, [
                component_result(r, self._member, self._nc, self._least, self._naming)
                for r in previous])
        for state, report in ((self._report, result), (self._component_report, parts)):
            k = -1.0 if report.k is None else float(report.k)
            discrete_state.get_mutable_vector(state).SetFromVector(
                np.concatenate([[t, k], report.flags]))

    def _calc_flags(self, context, output: BasicVector):
        output.SetFromVector(context.get_discrete_state(self._report).CopyToVector()[2:])

    def _calc_k(self, context, output: BasicVector):
        output.SetFromVector(context.get_discrete_state(self._report).CopyToVector()[1:2])
