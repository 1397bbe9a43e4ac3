"""The loading controller: the load line moves as fast as the run's own physics allows.

A DEM run is opened far faster than a lab test, and what that costs is the load's distance from
the quasi-static limit (``delam.runner.QuasiStaticCheck``). For a structure that follows its
static path, the natural measure of its speed is the dimensionless rate

    epsilon = v / (omega delta)

(v the load-point speed, delta its displacement, omega the Rayleigh frequency of the static
loading mode, ``delam.quasistatic.rayleigh``): the lag of a dynamic state behind the static one
as a fraction of the displacement, and exactly sqrt(K / U) for the kinetic energy K of the static
path's motion against its strain energy U. The load's distance from quasi-static grows in
proportion to it.

``LoadingController`` sets v = epsilon omega delta every *period* steps:

- omega is measured in the run: by one static solution of the lattice when the controller
  starts, then as the Rayleigh quotient of the run's own displacement field whenever *update*
  more primary bonds have broken and at every quasi-static check (the crack's growth lowers it);
- epsilon is ``free`` while the interface is not near failure: no interface bond has broken yet
  and the largest failure index (left side of Eq. 10) of the crack front's bonds (the test's
  ``front_roles``, from ``ParallelBondEngine.maxFailureIndexByRole`` and, for the bonds the
  InteractionLoop computes, ``Law2_ScGeom_ParallelBondPhys_Brittle.maxFailureIndexByRoleId``)
  is below ``near``. Where
  the softening bonds ahead of the tip break long before the front's primary bonds (mode II:
  doc/results.md), their first break is what announces the crack; where the front fails first,
  its index does. Only the dynamics must be small when the interface nears failure; the speed is
  ``tolerance / coefficient`` from then on, where *coefficient* is the ratio
  of the load's distance from quasi-static to epsilon, ``COEFFICIENT`` or the largest the run
  itself has measured: by a quasi-static check at the first step near failure (before the peak)
  and at each of ``QuasiStaticCheck``'s later checks. A rise slows the run at once, and is kept
  only as far as one more check a period of the loading mode later bears it out (the smaller of
  the two: ``calibrate``; the speed until then ``tolerance / pending``, ``target``);
- before the interface nears failure the speed is at least the one it will have there: ``free``
  omega delta_near, delta_near the displacement at which the intact lattice's statics put the
  front's failure index at ``near`` or the first interface bond at 1, whichever comes first (the
  speed of the static path is then constant, and the start-up's vibration, v / omega, is within
  ``free`` of delta_near);
- the speed moves toward its aim smoothly, with the time constant half a period of the loading
  mode (pi / omega), from the start rate (``DCBParams.rate``) on, so that a change of speed does
  not itself excite the specimen;
- at the crack's start, the first primary bond's break, the load line is held (*hold*): its speed
  drops at once to the floor below and stays there until no primary bond has broken for one period
  of the loading mode (2 pi / omega; at most ``HOLD_PERIODS`` periods in all), then rises back
  smoothly. In the quasi-static limit a crack that starts runs at a fixed displacement until it
  arrests; a run's crack needs time to run, during which a moving load line keeps loading the arm
  that has not yet unloaded (the load's excess then is about the line's advance over the arm's
  response time, whatever the tolerance). A crack that goes on growing at the floor's speed grows
  stably (an ELS's): it has caught up with its statics, and holding longer costs steps for
  nothing. So once a period, while the hold lasts, a quasi-static check (*hold_check*, the run's
  ``QuasiStaticCheck``) compares the run's load with the statics of its crack state, and the hold
  ends as soon as that distance is within the tolerance (the rows' ``hold_distance``). A check
  made over steps of the hold does not calibrate: its distance is the crack's relaxation, not the
  cost of a speed.

After the front has neared failure the speed never falls below ``FLOOR``, a tenth of the start rate (an
undamped run still progresses); it never exceeds ``v_max``, a speed at which the load line moves 1/1000 of a
particle diameter per step. The measured sqrt(K / U) is recorded beside epsilon: the difference is
the energy of vibrations and of breaks not yet damped. Nothing comes from the test's LEFM answer;
the test supplies its measurements (load, displacement, kinetic energy, its crack front's roles),
its statics (``delam.quasistatic``) and ``_change_rate``.
"""
import math

import numpy as np
from yade import O

from delam import engines

#: The load's distance from quasi-static per unit epsilon used until the run has measured its own
#: (``LoadingController.calibrate``): about the ratio that the main job measures at its peak and
#: after (its checks: 3.7 to 7.7, doc/results.md), and raised by the run where it finds more.
COEFFICIENT = 5.0
#: The crack front's failure index from which the controller aims at the tolerance: the load at
#: about 55% of the front's breaking load (the index grows with the square of the load).
NEAR = 0.3
#: epsilon before that (kinetic energy of the static path 1% of the strain energy): slowing down to
#: the tolerance's epsilon takes about a period of the loading mode, within the 0.83 delta / v
#: (some eight periods) from NEAR to failure.
FREE = 0.1
#: The longest hold at the crack's start, in periods of the loading mode: a crack that goes on
#: breaking at the floor's speed grows stably, and the controller's aim takes over.
HOLD_PERIODS = 10
#: The slowest speed once the front has neared failure, and the hold's, as a fraction of the start
#: rate: an undamped run still progresses.
FLOOR = 0.1


class LoadingController:
    """Sets the speed of *test*'s load line every *period* steps (module docstring). *tolerance*
    [-]: the distance from quasi-static the run aims at (``DCBParams.tolerance``). The test must
    provide ``load()``, ``displacement()``, ``kinetic_energy()``, ``broken_counts()``, ``scale``,
    ``d`` (particle diameter [m]), ``rate`` (the load line's speed now [m/s]), ``_change_rate``,
    ``engine``, ``lam.law`` (the law functor) and ``front_roles`` (names of the roles whose
    failure advances the crack). *hold*: whether the load line is held at the crack's start
    (module docstring; ``DCBParams.hold``).

    ``rows`` records every control step (``COLUMNS``)."""

    COLUMNS = ("iter", "displacement", "rate", "ratio", "failure_index", "epsilon", "frequency",
               "broken_primary", "near", "hold", "hold_distance")
    UNITS = ("-", "mm", "m/s", "-", "-", "-", "rad/s", "-", "-", "-", "-")
    #: what a row of an older checkpoint, without the last columns, had there: not held, no check
    PADDING = (0.0, math.nan)

    def __init__(self, test, tolerance, period=100, near=None, free=None, update=3, hold=True):
        near = NEAR if near is None else near
        free = FREE if free is None else free
        for name, value in (("tolerance", tolerance), ("near", near), ("free", free)):
            if not (isinstance(value, (int, float)) and 0 < value < 1):
                raise ValueError(f"{name} must lie in (0, 1), got {value!r}")
        if not (isinstance(update, int) and update >= 1):
            raise ValueError(f"update must be an integer >= 1, got {update!r}")
        self.test, self.tolerance, self.near, self.free, self.update = test, tolerance, near, free, update
        self.period = period
        self.coefficient, self.calibrations = COEFFICIENT, []  # (displacement [mm], distance, epsilon, coefficient)
        # a rise of the coefficient waiting for its confirming check (calibrate): the measured
        # value, the step from which that check is due; rises the confirming check did not bear out
        self.pending, self.confirm_at, self.unconfirmed = None, None, 0
        self.start_rate = test.rate
        self.v_max = 1e-3 * test.d / O.dt
        self.rows, self.was_near, self.epsilon = [], False, free
        # the hold at the crack's start (_hold): holding now; the step it began and ended (None:
        # not yet), the primary breaks counted and the step of the last one seen in it
        self.hold, self.holding, self.hold_from, self.hold_until = bool(hold), False, None, None
        self.hold_count, self.hold_break = 0, 0
        # the hold's own checks: a callable giving quasistatic.distance's dict now (delam.runner.attach
        # sets it), the step of the last one and the distance it found in this control step (the
        # row's hold_distance); why the hold ended
        self.hold_check, self.hold_checked, self.hold_distance, self.hold_end = None, None, math.nan, None
        self.omega, self.omega_at, self.free_rate = self._start()
        self.on_check = []  # quasi-static checks that calibrate (calibrate), run once the interface nears failure
        test.add_runner(self.control, period, "delamLoadingController")

    def _start(self):
        """(omega [rad/s], 0 primary breaks, the free phase's speed [m/s]) from one static solution
        of the intact lattice: its Rayleigh frequency (``delam.quasistatic.rayleigh``) and the
        displacement at which the front would reach ``near`` (its failure index grows with the
        square of the displacement); the free phase moves at epsilon = ``free`` there."""
        from delam import quasistatic, statics
        t = self.test
        u, _, energy = quasistatic.opening(t)
        omega = quasistatic.rayleigh(u, energy)
        bonds, arr = statics.interface_bonds()
        if not bonds:
            return omega, 0, t.rate
        front = np.array([arr["roles"][k].name in t.front_roles for k in arr["role"]], bool)
        index = statics.interface_response(arr, u)["failureIndex"]  # at a 1 mm load-point move
        # the failure index grows with the square of the displacement: the front reaches near, or
        # the first interface bond breaks (index 1), at these displacements [mm]
        at = [math.sqrt(self.near / index[front].max()) if np.any(front) and index[front].max() > 0 else math.inf,
              math.sqrt(1 / index.max()) if index.max() > 0 else math.inf]
        near = min(at) * 1e-3  # m
        return omega, 0, max(self.free * omega * near, t.rate) if math.isfinite(near) else t.rate

    @engines.timed("loading frequency")
    def _frequency(self):
        """omega now [rad/s]: before the load line has moved, the Rayleigh frequency of the static
        loading mode (one static solution, ``delam.quasistatic.loading_frequency``); after, the
        Rayleigh quotient of the run's own displacement field (the particles' displacements and
        rotations from their reference state, ``State.displ`` and ``State.rot``, storing
        U = P delta / 2 / scale): the statics of a broken lattice leave the DOFs that lost their
        bonds undetermined, the run does not."""
        from delam import quasistatic
        t = self.test
        strain = 0.5 * t.load() * t.displacement() / t.scale
        if strain <= 0:
            return quasistatic.loading_frequency(t)
        field = np.array([tuple(b.state.displ()) + tuple(b.state.rot()) for b in O.bodies])
        omega = quasistatic.rayleigh(field, strain)  # with the integrator's inertia per axis
        return omega if math.isfinite(omega) else self.omega

    # --- what it measures --------------------------------------------------------------------
    def ratio(self):
        """The measured sqrt(K / U) now [-], U = P delta / 2 / scale (inf before the structure
        carries load)."""
        t = self.test
        strain = 0.5 * t.load() * t.displacement() / t.scale
        return math.sqrt(t.kinetic_energy() / strain) if strain > 0 else math.inf

    def failure_index(self):
        """The largest failure index of the crack front's intact bonds in the last step [-]
        (``front_index``)."""
        return front_index(self.test)

    def target(self):
        """The epsilon aimed at now: ``free`` before the interface nears failure, ``tolerance /
        coefficient`` from then on (never faster than ``free``), the coefficient a rise waiting
        for its confirming check (``pending``, ``calibrate``) where it is larger: a lag the speed
        causes grows while the run waits a loading period for the second check, and one the check
        does not bear out costs a period at the slower speed."""
        slow = self.tolerance / max(self.coefficient, self.pending or 0.0)
        return min(slow, self.free) if self.was_near else max(slow, self.free)

    # --- what it does -----------------------------------------------------------------------
    def control(self):
        """One control step (a PyRunner every *period* steps)."""
        t = self.test
        counts = t.broken_counts()
        index, broken = self.failure_index(), counts[0]
        if not self.was_near and (index >= self.near or sum(counts) > 0):
            self.was_near = True
            for hook in self.on_check:  # the calibrating check (delam.runner.attach: QuasiStaticCheck.measure)
                hook()
        if broken >= self.omega_at + self.update:
            self.omega, self.omega_at = self._frequency(), broken
        self.hold_distance = math.nan
        self._hold(broken)
        delta = t.displacement()
        floor = FLOOR * self.start_rate if self.was_near else self.free_rate
        if self.holding:  # at once: the crack runs within a fraction of a period
            new = floor
        else:
            aim = min(max(self.target() * self.omega * delta, floor), self.v_max)
            # the speed relaxes toward its aim with the time constant pi / omega (in log: ratios matter)
            share = min(1.0, self.period * O.dt * self.omega / math.pi)
            new = t.rate * (aim / t.rate) ** share
        if new != t.rate:
            t._change_rate(new / t.rate)
        self.epsilon = t.rate / (self.omega * delta) if delta > 0 else math.inf
        self.rows.append((O.iter, delta * 1e3, t.rate, self.ratio(), index, self.epsilon, self.omega, broken,
                          float(self.was_near), float(self.holding), self.hold_distance))

    def _hold(self, broken):
        """Start, go on with or end the hold at the crack's start (module docstring), *broken*
        primary bonds broken so far."""
        if not self.hold or self.hold_until is not None:
            return
        if not self.holding:
            if broken > 0:
                self.holding, self.hold_from, self.hold_count, self.hold_break = True, O.iter, broken, O.iter
                self.hold_checked = O.iter
            return
        if broken > self.hold_count:
            self.hold_count, self.hold_break = broken, O.iter
        period = 2 * math.pi / self.omega / O.dt  # steps
        if O.iter - self.hold_break >= period:
            self._end_hold("quiet")
        elif O.iter - self.hold_from >= HOLD_PERIODS * period:
            self._end_hold("cap")
        elif self.hold_check is not None and O.iter - self.hold_checked >= period:
            self.hold_checked = O.iter
            self.hold_distance = float(self.hold_check()["distance"])
            if abs(self.hold_distance) <= self.tolerance:  # nan (a singular crack state) holds on
                self._end_hold("caught up")

    def _end_hold(self, why):
        """End the hold now; *why*: ``quiet`` (a period without a primary break), ``caught up``
        (a check within the tolerance) or ``cap`` (``HOLD_PERIODS``)."""
        self.holding, self.hold_until, self.hold_end = False, O.iter, why

    def calibrate(self, check, window):
        """Learn from a quasi-static check (``delam.quasistatic.distance``'s dict *check*) made over
        the last *window* steps: omega is measured again (``_frequency``), and the coefficient
        |distance| / epsilon (epsilon the median over those steps) if that is larger. The run only
        ever slows down for its checks, never speeds up on one that found little inertia; but a
        check that falls on a crack's jump sees the arm's own relaxation, which a slower speed
        would not take away. So a rise waits for a second check one period of the loading mode
        later (``confirm_due``; elsewhere in the crack's growth), and the coefficient takes the
        smaller of the two measurements: a lag that the speed causes is there at both. While the
        rise waits, the speed already aims at it (``target``)."""
        distance = float(check["distance"])
        if not math.isfinite(distance):  # a crack state whose statics has a mechanism
            self._defer()
            return
        self.omega, self.omega_at = self._frequency(), self.test.broken_counts()[0]
        start = O.iter - window
        if self.holding or (self.hold_until is not None and start < self.hold_until):
            self._defer()
            return  # the hold's relaxation, not the cost of a speed
        recent = [row[5] for row in self.rows if row[0] >= start]
        if not recent:
            self._defer()
            return
        eps = float(np.median(recent))
        measured = abs(distance) / eps
        if self.pending is None and measured > self.coefficient:
            self.pending, self.confirm_at = measured, O.iter + self._period_steps()
        else:
            if self.pending is not None:
                confirmed = min(measured, self.pending)
                self.unconfirmed += confirmed <= self.coefficient
                measured, self.pending, self.confirm_at = confirmed, None, None
            self.coefficient = max(measured, self.coefficient)
        self.calibrations.append((self.test.displacement() * 1e3, distance, eps, self.coefficient))

    def confirm_due(self):
        """Whether the check that confirms a rise of the coefficient (``calibrate``) is due now."""
        return self.pending is not None and not self.holding and O.iter >= self.confirm_at

    def _period_steps(self):
        """One period of the loading mode, 2 pi / omega [steps]."""
        return 2 * math.pi / self.omega / O.dt

    def _defer(self):
        """A confirming check that could not be used: the next one a period later."""
        if self.pending is not None:
            self.confirm_at = O.iter + self._period_steps()

    # --- checkpoints and outputs -------------------------------------------------------------
    def state(self):
        """What a checkpoint keeps."""
        return dict(rows=self.rows, coefficient=self.coefficient, calibrations=self.calibrations,
                    was_near=self.was_near, start_rate=self.start_rate, epsilon=self.epsilon,
                    omega=self.omega, omega_at=self.omega_at, free_rate=self.free_rate,
                    holding=self.holding, hold_from=self.hold_from, hold_until=self.hold_until,
                    hold_count=self.hold_count, hold_break=self.hold_break, hold_checked=self.hold_checked,
                    hold_end=self.hold_end, pending=self.pending, confirm_at=self.confirm_at,
                    unconfirmed=self.unconfirmed)

    def restore(self, state):
        """Continue from a checkpoint's *state*."""
        # rows of a checkpoint made before the hold's columns: not held, no check
        self.rows = [tuple(r) + self.PADDING[len(r) - len(self.COLUMNS):] if len(r) < len(self.COLUMNS) else tuple(r)
                     for r in state["rows"]]
        self.calibrations = [tuple(c) for c in state["calibrations"]]
        for key in ("coefficient", "was_near", "start_rate", "epsilon", "omega", "omega_at", "free_rate",
                    "holding", "hold_from", "hold_until", "hold_count", "hold_break", "hold_checked", "hold_end",
                    "pending", "confirm_at", "unconfirmed"):
            setattr(self, key, state.get(key, getattr(self, key)))
        if self.holding and self.hold_checked is None:  # a checkpoint made in a hold before its checks: from its start
            self.hold_checked = self.hold_from

    def summary(self):
        """dict: ``controlled`` (True), ``rate_min``, ``rate_max`` [m/s] (the speeds it used),
        ``coefficient`` (the last measured distance per unit epsilon) [-], ``epsilon`` (at the end)
        [-], ``rate_swings`` (how often the speed turned between rising and falling after a
        change of more than 10%: ``swings``) [-], ``calibrations`` (quasi-static checks it
        learnt from) [-], ``unconfirmed`` (rises of the coefficient its confirming check did not
        bear out, ``calibrate``) [-], ``hold_steps`` (steps of the hold at the crack's start, nan if none) [-],
        ``hold_end`` (why it ended: ``quiet``, ``caught up``, ``cap``; None if it did not),
        ``hold_checks`` (the quasi-static checks made in it) [-], and ``rate_near`` and
        ``fixed_steps`` (``fixed_equivalent``)."""
        rates = np.array([r[2] for r in self.rows]) if self.rows else np.array([self.test.rate])
        held = (self.hold_until if self.hold_until is not None else O.iter) - self.hold_from \
            if self.hold_from is not None else math.nan
        return dict(controlled=True, rate_min=float(rates.min()), rate_max=float(rates.max()),
                    coefficient=self.coefficient, epsilon=self.epsilon, rate_swings=len(swings(rates)),
                    calibrations=len(self.calibrations), unconfirmed=self.unconfirmed, hold_steps=float(held), hold_end=self.hold_end,
                    hold_checks=sum(1 for r in self.rows if math.isfinite(r[10])), **self.fixed_equivalent())

    def fixed_equivalent(self):
        """What a fixed rate as careful as this run would cost: dict ``rate_near`` [m/s], the
        median speed of the control steps once the interface neared failure (where the peak and
        the propagation branch are made, and so the run's accuracy), and ``fixed_steps`` [-], the
        steps a fixed rate at that speed would take from rest to the test's target at the present
        ``O.dt``; both NaN if the interface never neared failure. Where omega delta stays constant
        while the crack grows (a DCB: delta ~ a^2, omega ~ 1/a^2), the controlled speed is that
        fixed rate from the peak on, and the run saves only what it gained before it
        (doc/results.md, "The loading controller": what it can save on a DCB)."""
        near = np.array([r[2] for r in self.rows if r[8]])
        if not len(near):
            return dict(rate_near=math.nan, fixed_steps=math.nan)
        rate = float(np.median(near))
        return dict(rate_near=rate, fixed_steps=float(math.ceil(self.test.p.target / (rate * O.dt))))

    def write_csv(self, path):
        """Write ``rows`` to *path* (COLUMNS with units); returns *path*."""
        header = ",".join(f"{c}[{u}]" for c, u in zip(self.COLUMNS, self.UNITS))
        np.savetxt(path, np.array(self.rows, float).reshape(-1, len(self.COLUMNS)), delimiter=",",
                   header=header, comments="", fmt="%.9g")
        return path


def front_index(test):
    """The largest failure index (left side of Eq. 10, or of the roles' criterion) of the crack
    front's intact bonds of *test* (its ``front_roles``) in the last step [-], over the bond
    engine's bonds (``ParallelBondEngine.maxFailureIndexByRole``) and the law functor's
    (``Law2_ScGeom_ParallelBondPhys_Brittle.maxFailureIndexByRoleId``: the bonds where crack
    faces may touch, which the tests with contact leave to the InteractionLoop)."""
    from delam import packing
    values = [0.0]
    engine = test.engine
    if engine is not None:
        by_role = engine.maxFailureIndexByRole
        values += [by_role[k] for k, r in enumerate(engine.roles) if r.name in test.front_roles and k < len(by_role)]
    by_id = test.lam.law.maxFailureIndexByRoleId
    values += [by_id[packing.ROLE_IDS[name]] for name in test.front_roles]
    return max(values)


def swings(rates, least=0.1):
    """The swings of a speed history *rates*: the relative changes between its successive turning
    points (from rising to falling or back) larger than *least* [-]; a controller that oscillates
    on its own has many, one that answers the crack's breaks about two per break."""
    log = np.log(np.asarray(rates, float))
    d = np.diff(log)
    d = d[d != 0]
    if len(d) < 2:
        return np.array([])
    level = np.cumsum(np.r_[log[0], d])
    turns = np.r_[0, np.flatnonzero(np.sign(d[1:]) != np.sign(d[:-1])) + 1, len(d)]
    changes = np.abs(np.diff(level[turns]))
    return np.expm1(changes[changes > math.log1p(least)])
