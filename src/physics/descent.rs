//! The descent: steady-state estimates (Appendix B, Eq. 11) and the heave ODE (Eq. 3) integrated
//! from rest at the surface to the seabed.
//!
//! Two integrators agree to 1e-6 in landing time: [`simulate_reference`], fixed-step RK4 at the
//! mission's 0.02 s (the paper's Simulink ode4), and [`simulate`], adaptive Dormand–Prince 5(4)
//! for interactive use.

use super::lander::Dynamics;

/// Terminal velocity with quadratic drag only, v_t = sqrt(F_net / D_q), m/s (Appendix B, which
/// neglects the linear term). `None` when the lander does not sink (F_net ≤ 0) or has no
/// quadratic drag. The steady figures use [`super::lander::terminal_velocity_linear_m_s`], the
/// velocity at which the simulated descent's acceleration vanishes (the linear term included).
pub fn terminal_velocity_m_s(net_force_n: f64, quadratic_n_s2_m2: f64) -> Option<f64> {
    (net_force_n > 0.0 && quadratic_n_s2_m2 > 0.0).then(|| (net_force_n / quadratic_n_s2_m2).sqrt())
}

/// Steady descent time T = L / (3600·v), h, for depth L in m and speed v in m/s (Eq. 11).
pub fn descent_time_h(depth_m: f64, velocity_m_s: f64) -> f64 {
    depth_m / (3600.0 * velocity_m_s)
}

/// One point of a descent series.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Sample {
    /// Time since release, s.
    pub t_s: f64,
    /// Depth below the surface, m.
    pub depth_m: f64,
    /// Downward velocity, m/s.
    pub velocity_m_s: f64,
}

/// How a descent ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Reached the seabed.
    Landed {
        /// Time of touchdown, s (interpolated inside the last step).
        time_s: f64,
        /// Velocity at touchdown, m/s.
        velocity_m_s: f64,
    },
    /// Net force at the surface is not downward: the lander floats.
    DoesNotSink,
    /// Stopped sinking in mid-water (net force turned upward with depth).
    Stalled {
        /// When it stopped, s.
        time_s: f64,
        /// Where it stopped, m.
        depth_m: f64,
    },
    /// The integrator gave up: the state left the physical range (not finite, or faster than
    /// [`MAX_SPEED_M_S`]: a step too long for stiff drag), or the step budget ran out
    /// ([`MAX_ADAPTIVE_STEPS`], [`MAX_STEPS`]). Not a prediction.
    GaveUp {
        /// When it gave up, s.
        time_s: f64,
        /// Depth reached, m.
        depth_m: f64,
    },
    /// Still descending when the time limit ran out.
    TimedOut {
        /// The limit, s.
        time_s: f64,
        /// Depth reached, m.
        depth_m: f64,
    },
}

impl Outcome {
    /// Landing time, s, if it landed.
    pub fn landing_time_s(&self) -> Option<f64> {
        match *self {
            Outcome::Landed { time_s, .. } => Some(time_s),
            _ => None,
        }
    }

    /// Landing velocity, m/s, if it landed.
    pub fn landing_velocity_m_s(&self) -> Option<f64> {
        match *self {
            Outcome::Landed { velocity_m_s, .. } => Some(velocity_m_s),
            _ => None,
        }
    }

    /// A short verdict for people.
    pub fn describe(&self) -> String {
        match *self {
            Outcome::Landed {
                time_s,
                velocity_m_s,
            } => format!(
                "lands after {:.1} min at {velocity_m_s:.3} m/s",
                time_s / 60.0
            ),
            Outcome::DoesNotSink => "does not sink: the net force at the surface is upward".into(),
            Outcome::Stalled { time_s, depth_m } => format!(
                "stops sinking at {depth_m:.0} m after {:.1} min",
                time_s / 60.0
            ),
            Outcome::TimedOut { time_s, depth_m } => format!(
                "still descending at {depth_m:.0} m after {:.1} h (time limit)",
                time_s / 3600.0
            ),
            Outcome::GaveUp { time_s, depth_m } => format!(
                "not integrable: the integrator gave up at {depth_m:.0} m after {:.1} min (the \
                 drag is too stiff for the mass, or the state left the physical range); no \
                 prediction",
                time_s / 60.0
            ),
        }
    }
}

/// A simulated descent: the series and how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Descent {
    /// The series, from rest at the surface to the last state (touchdown when landed).
    pub samples: Vec<Sample>,
    /// How it ended.
    pub outcome: Outcome,
    /// Integrator steps taken.
    pub steps: usize,
}

/// Settings shared by both integrators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Seabed depth, m.
    pub depth_m: f64,
    /// Give up after this long, s.
    pub max_time_s: f64,
    /// Keep a sample about this often, s (0 keeps every step of the reference integrator).
    pub sample_interval_s: f64,
}

/// Fastest vertical speed a descent may reach, m/s: a free-falling lander moves at about 1 m/s;
/// a state faster than this is a numerical blow-up (a step too long for stiff drag), reported
/// as [`Outcome::GaveUp`], never as a landing.
pub const MAX_SPEED_M_S: f64 = 100.0;

/// Most integrator steps of one descent (adaptive or fixed-step): a descent that needs more
/// is reported as [`Outcome::GaveUp`], so every run ends within a few seconds.
pub const MAX_STEPS: usize = 100_000_000;

/// Most adaptive steps of one descent (each about seven force evaluations; a paper descent
/// takes a few hundred).
pub const MAX_ADAPTIVE_STEPS: usize = 2_000_000;

/// Most samples a series keeps (24 bytes each: 24 MB): the sample interval is raised to
/// `max_time_s / MAX_SAMPLES` if it is shorter.
pub const MAX_SAMPLES: usize = 1_000_000;

/// The sample interval actually used: `opts.sample_interval_s`, raised so that at most
/// [`MAX_SAMPLES`] samples fit in the time limit.
pub fn sample_interval_s(opts: &SimOptions) -> f64 {
    let floor = opts.max_time_s / MAX_SAMPLES as f64;
    if opts.sample_interval_s.is_finite() && opts.sample_interval_s > floor {
        opts.sample_interval_s
    } else {
        floor
    }
}

type State = [f64; 2];

#[inline]
fn deriv<D: Dynamics>(dynamics: &D, s: State) -> State {
    [s[1], dynamics.acceleration_m_s2(s[0], s[1])]
}

#[inline]
fn axpy(s: State, h: f64, k: State) -> State {
    [s[0] + h * k[0], s[1] + h * k[1]]
}

/// Cubic Hermite interpolation of depth and velocity over a step of length `h` from `(s0, a0)` to
/// `(s1, a1)` (a = dv/dt), at fraction `u` in [0, 1].
fn hermite(s0: State, a0: f64, s1: State, a1: f64, h: f64, u: f64) -> State {
    let h00 = (1.0 + 2.0 * u) * (1.0 - u) * (1.0 - u);
    let h10 = u * (1.0 - u) * (1.0 - u);
    let h01 = u * u * (3.0 - 2.0 * u);
    let h11 = u * u * (u - 1.0);
    let z = h00 * s0[0] + h10 * h * s0[1] + h01 * s1[0] + h11 * h * s1[1];
    let v = h00 * s0[1] + h10 * h * a0 + h01 * s1[1] + h11 * h * a1;
    [z, v]
}

/// Finds the fraction u in [0, 1] of a step where the interpolated depth reaches `depth_m`
/// (the step starts above it and ends at or below it), by bisection refined with Newton.
fn touchdown_fraction(s0: State, a0: f64, s1: State, a1: f64, h: f64, depth_m: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let mut u = if s1[0] > s0[0] {
        ((depth_m - s0[0]) / (s1[0] - s0[0])).clamp(0.0, 1.0)
    } else {
        0.5
    };
    for _ in 0..60 {
        let [z, v] = hermite(s0, a0, s1, a1, h, u);
        let f = z - depth_m;
        if f.abs() <= 1e-12 * depth_m.max(1.0) {
            break;
        }
        if f > 0.0 {
            hi = u;
        } else {
            lo = u;
        }
        let newton = u - f / (v * h);
        u = if v * h > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    u
}

/// One accepted integrator step: from `(t0, s0)` with acceleration `a0`, length `h`, to `s1`.
#[derive(Clone, Copy)]
struct Step {
    t0: f64,
    s0: State,
    a0: f64,
    h: f64,
    s1: State,
}

/// Common end-of-step logic: touchdown, stall or time-out. Returns `Some(outcome)` to stop.
fn end_of_step<D: Dynamics>(
    dynamics: &D,
    step: Step,
    opts: &SimOptions,
    samples: &mut Vec<Sample>,
) -> Option<Outcome> {
    let Step { t0, s0, a0, h, s1 } = step;
    let t1 = t0 + h;
    if !(s1[0].is_finite() && s1[1].abs() <= MAX_SPEED_M_S) {
        samples.push(Sample {
            t_s: t0,
            depth_m: s0[0],
            velocity_m_s: s0[1],
        });
        return Some(Outcome::GaveUp {
            time_s: t0,
            depth_m: s0[0],
        });
    }
    if s1[0] >= opts.depth_m {
        let a1 = dynamics.acceleration_m_s2(s1[0], s1[1]);
        let u = touchdown_fraction(s0, a0, s1, a1, h, opts.depth_m);
        let [_, v] = hermite(s0, a0, s1, a1, h, u);
        let time_s = t0 + u * h;
        samples.push(Sample {
            t_s: time_s,
            depth_m: opts.depth_m,
            velocity_m_s: v,
        });
        return Some(Outcome::Landed {
            time_s,
            velocity_m_s: v,
        });
    }
    let last = Sample {
        t_s: t1,
        depth_m: s1[0],
        velocity_m_s: s1[1],
    };
    if s1[1] <= 0.0 && dynamics.acceleration_m_s2(s1[0], s1[1]) <= 0.0 {
        samples.push(last);
        return Some(Outcome::Stalled {
            time_s: t1,
            depth_m: s1[0],
        });
    }
    if t1 >= opts.max_time_s {
        samples.push(last);
        return Some(Outcome::TimedOut {
            time_s: t1,
            depth_m: s1[0],
        });
    }
    None
}

fn start<D: Dynamics>(dynamics: &D) -> Result<(State, f64), Descent> {
    let s0 = [0.0, 0.0];
    let a0 = dynamics.acceleration_m_s2(0.0, 0.0);
    if a0 > 0.0 {
        Ok((s0, a0))
    } else {
        Err(Descent {
            samples: vec![Sample {
                t_s: 0.0,
                depth_m: 0.0,
                velocity_m_s: 0.0,
            }],
            outcome: Outcome::DoesNotSink,
            steps: 0,
        })
    }
}

/// Fixed-step classical RK4 from rest at the surface, step `step_s` (the paper's Simulink ode4
/// at 0.02 s, Sec. 4). The reference every faster path is tested against.
pub fn simulate_reference<D: Dynamics>(dynamics: &D, step_s: f64, opts: &SimOptions) -> Descent {
    let (mut s, mut a) = match start(dynamics) {
        Ok(x) => x,
        Err(d) => return d,
    };
    let h = step_s;
    let interval = sample_interval_s(opts);
    let keep_every = ((interval / h).round().min(1e15) as usize).max(1);
    let mut samples = vec![Sample {
        t_s: 0.0,
        depth_m: 0.0,
        velocity_m_s: 0.0,
    }];
    let mut steps = 0usize;
    loop {
        let t0 = steps as f64 * h;
        let k1 = [s[1], a];
        let k2 = deriv(dynamics, axpy(s, 0.5 * h, k1));
        let k3 = deriv(dynamics, axpy(s, 0.5 * h, k2));
        let k4 = deriv(dynamics, axpy(s, h, k3));
        let s1 = [
            s[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
            s[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        ];
        steps += 1;
        if let Some(outcome) = end_of_step(
            dynamics,
            Step {
                t0,
                s0: s,
                a0: a,
                h,
                s1,
            },
            opts,
            &mut samples,
        ) {
            return Descent {
                samples,
                outcome,
                steps,
            };
        }
        s = s1;
        a = dynamics.acceleration_m_s2(s[0], s[1]);
        if steps >= MAX_STEPS {
            samples.push(Sample {
                t_s: steps as f64 * h,
                depth_m: s[0],
                velocity_m_s: s[1],
            });
            return Descent {
                samples,
                outcome: Outcome::GaveUp {
                    time_s: steps as f64 * h,
                    depth_m: s[0],
                },
                steps,
            };
        }
        if steps.is_multiple_of(keep_every) {
            samples.push(Sample {
                t_s: steps as f64 * h,
                depth_m: s[0],
                velocity_m_s: s[1],
            });
        }
    }
}

// Dormand–Prince 5(4) tableau (the dynamics are autonomous, so the c_i nodes are not needed).
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: fifth-order minus fourth-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// One Dormand–Prince 5(4) step of `h` s from state `s` with acceleration `a`: the 5th-order
/// state, its acceleration (the FSAL stage) and the embedded error estimate (depth m,
/// velocity m/s). Dormand & Prince (1980), the tableau above.
#[inline]
fn dopri_step<D: Dynamics>(dynamics: &D, s: State, a: f64, h: f64) -> (State, f64, [f64; 2]) {
    let k1 = [s[1], a];
    let k2 = deriv(dynamics, axpy(s, h * A21, k1));
    let y3 = [
        s[0] + h * (A31 * k1[0] + A32 * k2[0]),
        s[1] + h * (A31 * k1[1] + A32 * k2[1]),
    ];
    let k3 = deriv(dynamics, y3);
    let y4 = [
        s[0] + h * (A41 * k1[0] + A42 * k2[0] + A43 * k3[0]),
        s[1] + h * (A41 * k1[1] + A42 * k2[1] + A43 * k3[1]),
    ];
    let k4 = deriv(dynamics, y4);
    let y5 = [
        s[0] + h * (A51 * k1[0] + A52 * k2[0] + A53 * k3[0] + A54 * k4[0]),
        s[1] + h * (A51 * k1[1] + A52 * k2[1] + A53 * k3[1] + A54 * k4[1]),
    ];
    let k5 = deriv(dynamics, y5);
    let y6 = [
        s[0] + h * (A61 * k1[0] + A62 * k2[0] + A63 * k3[0] + A64 * k4[0] + A65 * k5[0]),
        s[1] + h * (A61 * k1[1] + A62 * k2[1] + A63 * k3[1] + A64 * k4[1] + A65 * k5[1]),
    ];
    let k6 = deriv(dynamics, y6);
    let s1 = [
        s[0] + h * (B1 * k1[0] + B3 * k3[0] + B4 * k4[0] + B5 * k5[0] + B6 * k6[0]),
        s[1] + h * (B1 * k1[1] + B3 * k3[1] + B4 * k4[1] + B5 * k5[1] + B6 * k6[1]),
    ];
    let k7 = deriv(dynamics, s1);
    let err_z = h * (E1 * k1[0] + E3 * k3[0] + E4 * k4[0] + E5 * k5[0] + E6 * k6[0] + E7 * k7[0]);
    let err_v = h * (E1 * k1[1] + E3 * k3[1] + E4 * k4[1] + E5 * k5[1] + E6 * k6[1] + E7 * k7[1]);
    (s1, k7[1], [err_z, err_v])
}

/// A descent that stops where it is, at `t_s` in state `s`, after `steps` steps (the dynamics
/// could not be integrated further).
fn gave_up(mut samples: Vec<Sample>, t_s: f64, s: State, steps: usize) -> Descent {
    samples.push(Sample {
        t_s,
        depth_m: s[0],
        velocity_m_s: s[1],
    });
    Descent {
        samples,
        outcome: Outcome::GaveUp {
            time_s: t_s,
            depth_m: s[0],
        },
        steps,
    }
}

/// Appends the uniform samples that fall inside the accepted step from `t` (state `s`,
/// acceleration `a`) to `t + h` (`s1`, `a1`), by cubic Hermite interpolation, stopping at a
/// touchdown inside the step (which [`end_of_step`] appends); advances `next_sample_t`.
fn samples_in_step(
    samples: &mut Vec<Sample>,
    next_sample_t: &mut f64,
    interval: f64,
    depth_m: f64,
    (t, h): (f64, f64),
    (s, a): (State, f64),
    (s1, a1): (State, f64),
) {
    let t1 = t + h;
    let landed_u = if s1[0] >= depth_m {
        touchdown_fraction(s, a, s1, a1, h, depth_m)
    } else {
        1.0
    };
    while *next_sample_t < t + landed_u * h && *next_sample_t <= t1 {
        let u = (*next_sample_t - t) / h;
        let [z, v] = hermite(s, a, s1, a1, h, u);
        samples.push(Sample {
            t_s: *next_sample_t,
            depth_m: z,
            velocity_m_s: v,
        });
        *next_sample_t += interval;
    }
}

/// Adaptive Dormand–Prince 5(4) from rest at the surface with relative tolerance `tolerance`,
/// samples every `opts.sample_interval_s` by cubic Hermite interpolation inside each step, and
/// touchdown found inside the last step. Agrees with [`simulate_reference`] at 0.02 s to 1e-6
/// in landing time at `tolerance` = 1e-10 (tested), in a few hundred steps instead of ~440 000.
pub fn simulate<D: Dynamics>(dynamics: &D, tolerance: f64, opts: &SimOptions) -> Descent {
    let (mut s, mut a) = match start(dynamics) {
        Ok(x) => x,
        Err(d) => return d,
    };
    let mut samples = vec![Sample {
        t_s: 0.0,
        depth_m: 0.0,
        velocity_m_s: 0.0,
    }];
    // Error scales: a depth error is judged against the seabed depth, a velocity error against
    // the first second's velocity gain (about the order of the terminal velocity's transient).
    let z_scale = opts.depth_m.max(1.0);
    let v_scale = a.abs().max(1e-6) * 10.0;
    let mut t = 0.0_f64;
    let mut h = 0.1_f64;
    let max_step_s = 600.0_f64.min(opts.max_time_s);
    let mut steps = 0usize;
    let interval = sample_interval_s(opts);
    let mut next_sample_t = if interval > 0.0 {
        interval
    } else {
        f64::INFINITY
    };
    loop {
        h = h.min(max_step_s);
        let (s1, a1, [err_z, err_v]) = dopri_step(dynamics, s, a, h);
        let err = (err_z.abs() / (tolerance * z_scale)).max(err_v.abs() / (tolerance * v_scale));
        steps += 1;
        if !err.is_finite() || err > 1.0 {
            let factor = if err.is_finite() {
                (0.9 * err.powf(-0.2)).clamp(0.1, 0.9)
            } else {
                0.1
            };
            h *= factor;
            if h < 1e-9 || steps >= MAX_ADAPTIVE_STEPS {
                // The dynamics are not smooth enough to integrate: stop where we are.
                return gave_up(samples, t, s, steps);
            }
            continue;
        }
        samples_in_step(
            &mut samples,
            &mut next_sample_t,
            interval,
            opts.depth_m,
            (t, h),
            (s, a),
            (s1, a1),
        );
        let step = Step {
            t0: t,
            s0: s,
            a0: a,
            h,
            s1,
        };
        if let Some(outcome) = end_of_step(dynamics, step, opts, &mut samples) {
            return Descent {
                samples,
                outcome,
                steps,
            };
        }
        if steps >= MAX_ADAPTIVE_STEPS {
            return gave_up(samples, t + h, s1, steps);
        }
        t += h;
        s = s1;
        a = a1;
        let grow = if err > 0.0 {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        } else {
            5.0
        };
        h *= grow;
    }
}
