//! The 14 generalised coordinates of the model, in the order of the paper's eq. 5.

/// Number of generalised coordinates (degrees of freedom).
pub const N_DOF: usize = 14;
/// Number of road inputs, one under each wheel.
pub const N_WHEELS: usize = 4;

/// A generalised coordinate; its discriminant is its index in `q` (eq. 5).
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(usize)]
pub enum Coordinate {
    /// Passenger (seat) vertical displacement `r_dz`, m.
    r_dz,
    /// Passenger lateral displacement `r_dy`, m.
    r_dy,
    /// Body vertical displacement at the centre of mass `r_cz`, m.
    r_cz,
    /// Body lateral displacement `r_cy`, m.
    r_cy,
    /// Body pitch `theta_cy`, rad.
    theta_cy,
    /// Body roll `theta_cx`, rad.
    theta_cx,
    /// Wheel 1 (right front) vertical displacement, m.
    r_w1z,
    /// Wheel 2 (left front) vertical displacement, m.
    r_w2z,
    /// Wheel 3 (right rear) vertical displacement, m.
    r_w3z,
    /// Wheel 4 (left rear) vertical displacement, m.
    r_w4z,
    /// Wheel 1 (right front) lateral displacement, m.
    r_w1y,
    /// Wheel 2 (left front) lateral displacement, m.
    r_w2y,
    /// Wheel 3 (right rear) lateral displacement, m.
    r_w3y,
    /// Wheel 4 (left rear) lateral displacement, m.
    r_w4y,
}

impl Coordinate {
    /// All coordinates in the order of eq. 5.
    pub const ALL: [Coordinate; N_DOF] = [
        Coordinate::r_dz,
        Coordinate::r_dy,
        Coordinate::r_cz,
        Coordinate::r_cy,
        Coordinate::theta_cy,
        Coordinate::theta_cx,
        Coordinate::r_w1z,
        Coordinate::r_w2z,
        Coordinate::r_w3z,
        Coordinate::r_w4z,
        Coordinate::r_w1y,
        Coordinate::r_w2y,
        Coordinate::r_w3y,
        Coordinate::r_w4y,
    ];

    /// Vertical wheel coordinates, wheel 1 to 4.
    pub const WHEEL_Z: [Coordinate; N_WHEELS] = [
        Coordinate::r_w1z,
        Coordinate::r_w2z,
        Coordinate::r_w3z,
        Coordinate::r_w4z,
    ];

    /// Lateral wheel coordinates, wheel 1 to 4.
    pub const WHEEL_Y: [Coordinate; N_WHEELS] = [
        Coordinate::r_w1y,
        Coordinate::r_w2y,
        Coordinate::r_w3y,
        Coordinate::r_w4y,
    ];

    /// Index of the coordinate in `q`.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The paper's symbol, as used in CSV headers (`theta_cx`).
    pub fn name(self) -> &'static str {
        const NAMES: [&str; N_DOF] = [
            "r_dz", "r_dy", "r_cz", "r_cy", "theta_cy", "theta_cx", "r_w1z", "r_w2z", "r_w3z",
            "r_w4z", "r_w1y", "r_w2y", "r_w3y", "r_w4y",
        ];
        NAMES[self.index()]
    }

    /// What the coordinate's motion is called, in a mode label (`"body bounce"`).
    pub fn motion(self) -> &'static str {
        const MOTIONS: [&str; N_DOF] = [
            "seat vertical",
            "seat lateral",
            "body bounce",
            "body lateral",
            "body pitch",
            "body roll",
            "wheel 1 hop",
            "wheel 2 hop",
            "wheel 3 hop",
            "wheel 4 hop",
            "wheel 1 lateral",
            "wheel 2 lateral",
            "wheel 3 lateral",
            "wheel 4 lateral",
        ];
        MOTIONS[self.index()]
    }

    /// The SI unit of the coordinate: `m` or `rad`.
    pub fn unit(self) -> &'static str {
        match self {
            Coordinate::theta_cy | Coordinate::theta_cx => "rad",
            _ => "m",
        }
    }

    /// `true` for the lateral coordinates, which the road does not drive directly.
    pub fn is_lateral(self) -> bool {
        matches!(
            self,
            Coordinate::r_dy
                | Coordinate::r_cy
                | Coordinate::r_w1y
                | Coordinate::r_w2y
                | Coordinate::r_w3y
                | Coordinate::r_w4y
        )
    }

    /// `true` for the vertical displacements (seat, body and wheels), not the angles.
    pub fn is_vertical(self) -> bool {
        !self.is_lateral() && self.unit() == "m"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_follow_eq_5() {
        for (i, q) in Coordinate::ALL.iter().enumerate() {
            assert_eq!(q.index(), i);
        }
        assert_eq!(Coordinate::theta_cx.name(), "theta_cx");
        assert_eq!(Coordinate::ALL.iter().filter(|q| q.is_lateral()).count(), 6);
        assert_eq!(
            Coordinate::ALL.iter().filter(|q| q.is_vertical()).count(),
            6
        );
    }
}
