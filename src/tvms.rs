//! Time-varying mesh stiffness over a full pinion revolution.
//!
//! The integrator never sees a jump inside a step: it asks for the [`ContactSegment`] that
//! holds the current pinion angle, integrates up to the segment's end, and evaluates the
//! stiffness on that segment's smooth branch ([`MeshStiffness::stiffness_on_segment`]) at
//! every stage, even a stage that lands a hair past the breakpoint.

/// A stretch of pinion angle between two consecutive tooth entry/exit angles, on which the
/// number of tooth pairs in contact is fixed and the mesh stiffness is smooth.
///
/// `start` and `end` are in the same unreduced pinion angle as the query (rad), so a caller
/// that lets θ1 grow without bound can compare directly; `index` names the branch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSegment {
    /// Pinion angle where this contact regime begins (rad, unreduced).
    pub start: f64,
    /// Pinion angle where it ends: the next tooth entry or exit (rad, unreduced).
    pub end: f64,
    /// Tooth pairs in contact on this segment.
    pub pairs_in_contact: u32,
    /// Branch identifier, opaque to callers; pass it back to `stiffness_on_segment`.
    pub index: usize,
}

/// What the dynamics needs from a mesh stiffness: smooth branches between exact breakpoints.
pub trait MeshStiffness {
    /// The segment with `start <= theta1 < end`.
    fn segment_at(&self, theta1: f64) -> ContactSegment;

    /// Mesh stiffness (N/m) on the smooth branch of `segment`, evaluated at `theta1`.
    /// Must stay valid (smoothly extended) a little outside `[start, end)`.
    fn stiffness_on_segment(&self, segment: &ContactSegment, theta1: f64) -> f64;

    /// Mesh stiffness (N/m) at pinion angle `theta1` (rad, any value).
    fn mesh_stiffness(&self, theta1: f64) -> f64 {
        let segment = self.segment_at(theta1);
        self.stiffness_on_segment(&segment, theta1)
    }
}

/// A constant mesh stiffness: one endless segment. A test hook for the dynamics (analytic
/// equilibria, free vibration) and a baseline for comparisons.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantStiffness {
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Pairs reported in contact.
    pub pairs_in_contact: u32,
}

impl MeshStiffness for ConstantStiffness {
    fn segment_at(&self, _theta1: f64) -> ContactSegment {
        ContactSegment {
            start: f64::NEG_INFINITY,
            end: f64::INFINITY,
            pairs_in_contact: self.pairs_in_contact,
            index: 0,
        }
    }

    fn stiffness_on_segment(&self, _segment: &ContactSegment, _theta1: f64) -> f64 {
        self.stiffness
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_stiffness_has_one_endless_segment() {
        let k = ConstantStiffness {
            stiffness: 3.0e8,
            pairs_in_contact: 1,
        };
        let s = k.segment_at(123.0);
        assert!(s.start < -1e300 && s.end > 1e300);
        assert_eq!(k.mesh_stiffness(-5.0), 3.0e8);
    }
}
