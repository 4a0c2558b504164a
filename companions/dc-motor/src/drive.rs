//! Physics of the speed-controlled DC drive, free of any FFI: a separately excited DC motor
//! (armature `L di/dt = u − R i − k w`, torque `k i`) fed by a cascade of a PI speed
//! controller (torque demand, limited, back-calculation anti-windup) and a proportional
//! current controller with EMF feed-forward (armature voltage, limited). The speed
//! reference follows the set-point through a rate limiter, so a start from rest is a ramp.
//!
//! The shaft speed `w` is an input held constant over a step (the co-simulation master's
//! zero-order hold); the rotor inertia belongs to the mechanical model that produces `w`.

/// Tunable and fixed parameters of the drive (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveParams {
    /// Armature resistance R, Ω.
    pub resistance: f64,
    /// Armature inductance L, H.
    pub inductance: f64,
    /// Motor constant k = k_t = k_e, N·m/A (= V·s/rad in SI).
    pub motor_constant: f64,
    /// Speed set-point, rad/s.
    pub speed_set_point: f64,
    /// Largest rate of change of the speed reference, rad/s².
    pub ramp_rate: f64,
    /// Speed controller proportional gain, N·m·s/rad.
    pub speed_kp: f64,
    /// Speed controller integral gain, N·m/rad.
    pub speed_ki: f64,
    /// Current controller proportional gain, V/A.
    pub current_gain: f64,
    /// Limit of the torque demand, N·m (symmetric).
    pub torque_limit: f64,
    /// Limit of the armature voltage, V (symmetric).
    pub voltage_limit: f64,
    /// Largest internal RK4 step, s.
    pub max_step: f64,
}

impl Default for DriveParams {
    /// A 4 kW-class drive for the gear pair: 20 N·m at the pinion at 30 Hz needs 40 A and
    /// about 102 V, well inside the limits. On the gear pair's 1.87e-3 kg·m² (pinion plus
    /// gear reflected) and the default load's slope, the speed loop's closed-loop poles lie
    /// near −57 and −187 rad/s (settled in ≈ 0.07 s); the current loop closes in 0.2 ms.
    fn default() -> Self {
        DriveParams {
            resistance: 0.2,
            inductance: 2e-3,
            motor_constant: 0.5,
            speed_set_point: 2.0 * std::f64::consts::PI * 30.0,
            ramp_rate: 2.0 * std::f64::consts::PI * 30.0 / 0.1,
            speed_kp: 0.3,
            speed_ki: 20.0,
            current_gain: 10.0,
            torque_limit: 40.0,
            voltage_limit: 200.0,
            max_step: 2e-5,
        }
    }
}

/// A parameter the drive cannot run with.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DriveError {
    /// The named parameter is out of its range.
    #[error("parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// FMU variable name of the parameter.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
}

fn check(name: &'static str, value: f64, ok: bool, reason: &'static str) -> Result<(), DriveError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(DriveError::InvalidParameter {
            name,
            value,
            reason,
        })
    }
}

impl DriveParams {
    /// Checks every parameter; the error names the first bad one by its FMU name.
    pub fn validate(&self) -> Result<(), DriveError> {
        let positive = |name, v: f64| check(name, v, v > 0.0, "must be positive");
        let non_negative = |name, v: f64| check(name, v, v >= 0.0, "must not be negative");
        positive("armature.R", self.resistance)?;
        positive("armature.L", self.inductance)?;
        positive("motor.k", self.motor_constant)?;
        check(
            "controller.w_set",
            self.speed_set_point,
            true,
            "must be finite",
        )?;
        positive("controller.ramp_rate", self.ramp_rate)?;
        // kp > 0 also sets the anti-windup tracking time Ti = kp/ki.
        positive("controller.kp", self.speed_kp)?;
        non_negative("controller.ki", self.speed_ki)?;
        non_negative("controller.kc", self.current_gain)?;
        positive("limit.tau_max", self.torque_limit)?;
        positive("limit.u_max", self.voltage_limit)?;
        positive("solver.max_step", self.max_step)?;
        Ok(())
    }
}

/// The drive's dynamic state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriveState {
    /// Armature current, A.
    pub current: f64,
    /// Integral part of the torque demand, N·m.
    pub integral: f64,
    /// Rate-limited speed reference, rad/s.
    pub speed_reference: f64,
}

impl DriveState {
    /// Number of values in [`DriveState::to_array`].
    pub const LEN: usize = 3;

    /// The state as plain numbers (for FMU-state snapshots).
    pub fn to_array(&self) -> [f64; Self::LEN] {
        [self.current, self.integral, self.speed_reference]
    }

    /// Inverse of [`DriveState::to_array`].
    pub fn from_array(a: &[f64; Self::LEN]) -> Self {
        DriveState {
            current: a[0],
            integral: a[1],
            speed_reference: a[2],
        }
    }
}

/// Controller signals at one instant, for diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriveSignals {
    /// Limited torque demand of the speed controller, N·m.
    pub torque_demand: f64,
    /// Limited armature voltage, V.
    pub voltage: f64,
}

/// The speed-controlled drive.
#[derive(Clone, Debug, PartialEq)]
pub struct DcDrive {
    /// Parameters (tunable ones may change between steps; call [`DriveParams::validate`]).
    pub params: DriveParams,
    /// State.
    pub state: DriveState,
}

impl DcDrive {
    /// A drive at `speed` (the reference starts there: a bumpless start) delivering
    /// `torque` (armature current and integral part preset to it).
    pub fn start(params: DriveParams, speed: f64, torque: f64) -> Result<Self, DriveError> {
        params.validate()?;
        check("w", speed, true, "must be finite")?;
        check("tau_start", torque, true, "must be finite")?;
        Ok(DcDrive {
            params,
            state: DriveState {
                current: torque / params.motor_constant,
                integral: torque,
                speed_reference: speed,
            },
        })
    }

    /// Electromagnetic torque on the shaft, N·m (an accelerating torque).
    pub fn torque(&self) -> f64 {
        self.params.motor_constant * self.state.current
    }

    /// The speed reference `elapsed` seconds after a step began at reference `start`.
    fn reference(&self, start: f64, elapsed: f64) -> f64 {
        let limit = self.params.ramp_rate * elapsed;
        start + (self.params.speed_set_point - start).clamp(-limit, limit)
    }

    /// Controller outputs and state derivatives (di/dt, d(integral)/dt).
    fn evaluate(
        &self,
        reference: f64,
        speed: f64,
        current: f64,
        integral: f64,
    ) -> (DriveSignals, [f64; 2]) {
        let p = &self.params;
        let error = reference - speed;
        let demand_unlimited = p.speed_kp * error + integral;
        let torque_demand = demand_unlimited.clamp(-p.torque_limit, p.torque_limit);
        // Back-calculation with tracking time kp/ki: the integral stops growing while the
        // demand is limited, so leaving the limit does not overshoot.
        let d_integral = p.speed_ki * (error + (torque_demand - demand_unlimited) / p.speed_kp);
        let current_reference = torque_demand / p.motor_constant;
        let emf = p.motor_constant * speed;
        let voltage = (p.resistance * current_reference
            + emf
            + p.current_gain * (current_reference - current))
            .clamp(-p.voltage_limit, p.voltage_limit);
        let d_current = (voltage - p.resistance * current - emf) / p.inductance;
        (
            DriveSignals {
                torque_demand,
                voltage,
            },
            [d_current, d_integral],
        )
    }

    /// Controller signals at the current state for a shaft at `speed`.
    pub fn signals(&self, speed: f64) -> DriveSignals {
        self.evaluate(
            self.state.speed_reference,
            speed,
            self.state.current,
            self.state.integral,
        )
        .0
    }

    /// Advances by `dt` > 0 seconds with the shaft speed held at `speed` (RK4 in equal
    /// substeps no longer than `max_step`).
    pub fn advance(&mut self, speed: f64, dt: f64) {
        let substeps = (dt / self.params.max_step).ceil().max(1.0);
        let h = dt / substeps;
        // Bounded by dt/max_step, which the FMI host controls; f64 → u64 saturates.
        let n = substeps as u64;
        let start_reference = self.state.speed_reference;
        let mut x = [self.state.current, self.state.integral];
        let deriv = |s: f64, x: [f64; 2]| {
            self.evaluate(self.reference(start_reference, s), speed, x[0], x[1])
                .1
        };
        for k in 0..n {
            let s = h * k as f64;
            let k1 = deriv(s, x);
            let k2 = deriv(
                s + 0.5 * h,
                [x[0] + 0.5 * h * k1[0], x[1] + 0.5 * h * k1[1]],
            );
            let k3 = deriv(
                s + 0.5 * h,
                [x[0] + 0.5 * h * k2[0], x[1] + 0.5 * h * k2[1]],
            );
            let k4 = deriv(s + h, [x[0] + h * k3[0], x[1] + h * k3[1]]);
            for i in 0..2 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        self.state = DriveState {
            current: x[0],
            integral: x[1],
            speed_reference: self.reference(start_reference, dt),
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PINION_INERTIA_REFLECTED: f64 = 1.87e-3;

    /// Drive + rigid inertia + viscous load, integrated by hand with the drive's own step.
    fn spin_up(params: DriveParams, load: f64, t_end: f64) -> (DcDrive, f64) {
        let mut drive = DcDrive::start(params, 0.0, 0.0).unwrap();
        let (h, mut w) = (1e-5, 0.0);
        for _ in 0..(t_end / h).round() as usize {
            let tau = drive.torque();
            drive.advance(w, h);
            w += h * (tau - load * w) / PINION_INERTIA_REFLECTED;
        }
        (drive, w)
    }

    #[test]
    fn reaches_the_set_point_and_balances_the_load() {
        let p = DriveParams::default();
        let load = 20.0 / p.speed_set_point;
        let (drive, w) = spin_up(p, load, 0.6);
        assert!((w / p.speed_set_point - 1.0).abs() < 1e-4, "w = {w}");
        assert!(
            (drive.torque() - 20.0).abs() < 0.01,
            "tau = {}",
            drive.torque()
        );
        // Steady state of the current loop: u = R i + k w exactly.
        let s = drive.signals(w);
        assert!(
            (s.voltage - (p.resistance * drive.state.current + p.motor_constant * w)).abs() < 0.01
        );
    }

    #[test]
    fn torque_limit_holds_during_a_step_of_the_set_point() {
        let p = DriveParams {
            ramp_rate: 1e9,
            ..DriveParams::default()
        };
        let mut drive = DcDrive::start(p, 0.0, 0.0).unwrap();
        let mut peak: f64 = 0.0;
        for _ in 0..2000 {
            drive.advance(0.0, 1e-5);
            peak = peak.max(drive.torque());
        }
        // Stalled shaft: the demand saturates, the current loop settles on the limit.
        assert!(peak <= p.torque_limit * 1.001, "peak {peak}");
        assert!((drive.torque() - p.torque_limit).abs() < 0.05 * p.torque_limit);
        // Anti-windup: the integral part is held near the limit instead of growing with t.
        assert!(
            drive.state.integral < 2.0 * p.torque_limit,
            "{}",
            drive.state.integral
        );
    }

    #[test]
    fn voltage_limit_caps_the_speed() {
        let p = DriveParams {
            voltage_limit: 50.0,
            ..DriveParams::default()
        };
        let (drive, w) = spin_up(p, 0.0, 1.0);
        // No load: the EMF alone meets the voltage limit, u = k w.
        assert!(w < 50.0 / p.motor_constant * 1.001, "w = {w}");
        assert!(drive.signals(w).voltage <= 50.0);
    }

    #[test]
    fn ramp_limits_the_reference_rate() {
        let p = DriveParams::default();
        let mut drive = DcDrive::start(p, 0.0, 0.0).unwrap();
        drive.advance(0.0, 0.01);
        assert!((drive.state.speed_reference - p.ramp_rate * 0.01).abs() < 1e-9);
        drive.advance(0.0, 1.0);
        assert_eq!(drive.state.speed_reference, p.speed_set_point);
    }

    #[test]
    fn step_splitting_does_not_change_the_result_beyond_rk4_error() {
        let p = DriveParams::default();
        let mut a = DcDrive::start(p, 0.0, 0.0).unwrap();
        let mut b = a.clone();
        a.advance(10.0, 1e-3);
        for _ in 0..10 {
            b.advance(10.0, 1e-4);
        }
        assert!((a.state.current - b.state.current).abs() < 1e-6 * a.state.current.abs().max(1.0));
    }

    #[test]
    fn bad_parameters_are_named() {
        let p = DriveParams {
            speed_kp: 0.0,
            ..DriveParams::default()
        };
        let e = DcDrive::start(p, 0.0, 0.0).unwrap_err();
        assert!(e.to_string().contains("controller.kp"), "{e}");
        let p = DriveParams {
            inductance: f64::NAN,
            ..DriveParams::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("armature.L"));
    }
}
