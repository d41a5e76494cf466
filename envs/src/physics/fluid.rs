//! Hydraulic fluid properties and the constitutive law of one lumped fluid node: pressure as a
//! function of the node's free volume, with liquid + wall compliance, entrained isothermal air,
//! an optional polytropic gas accumulator with a membrane stop, and a cavitation floor.
//!
//! A node holds liquid content `L` [m³] in a geometric volume `V` [m³]. Its free volume
//! `φ = V + V_acc − L` balances the gas volumes against the liquid/wall compression:
//!
//! ```text
//! φ = K/p + V_gas,acc(p) − C (p − p_atm)
//!   C = V_nom (1/β_liquid + 1/β_wall)          liquid + wall compliance [m³/Pa]
//!   K = α V_nom p_atm                          entrained air, isothermal: p V_air = K [Pa·m³]
//!   V_gas,acc = V_acc (p_pre / p)^(1/n)  for p ≥ p_pre, V_acc below (membrane on its stop)
//! ```
//!
//! with the accumulator's polytropic index `n` (1 isothermal, 1.4 adiabatic nitrogen). Without
//! the accumulator, below its precharge, or at `n = 1` each branch is a quadratic in `p`, solved
//! in closed form; the polytropic gas branch is solved by Newton's method from the isothermal
//! root, which lies below the polytropic one, so the iteration on this convex, decreasing law
//! rises monotonically to the root. The pressure never falls below
//! the air-release pressure: beyond that free volume the node holds a cavity, and the content
//! must first refill it before the pressure rises again. Because `p` depends on `V − L` only,
//! the law derives from a potential `Ψ(φ)` with `∂Ψ/∂V = −(p − p_atm)` and `∂Ψ/∂L = p − p_atm`:
//! piston work and pipe flow exchange energy exactly, and mass (content) is a state.
use serde::{Deserialize, Serialize};

use crate::error::{positive, ConfigError};
use crate::limits::{positive_at_most, within};

/// Properties of the hydraulic fluid (DOT 5 brake fluid by default; the paper gives none).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FluidConfig {
    /// Density `ρ` [kg/m³] (DOT 5 silicone brake fluid ≈ 965).
    pub density: f64,
    /// Kinematic viscosity `ν` [m²/s] (DOT 5: 15–50 mm²/s at 25 °C for its siloxane base,
    /// 30 by default; see `his-paper.toml` for the sources).
    pub kinematic_viscosity: f64,
    /// Liquid bulk modulus `β` [Pa] (≈ 1 GPa for brake fluids).
    pub bulk_modulus: f64,
    /// Effective bulk modulus of the walls (steel tubes and barrels) [Pa].
    pub wall_bulk_modulus: f64,
    /// Entrained free-air volume fraction at atmospheric pressure [–] (tools default ~0.5 %).
    pub air_fraction: f64,
    /// Air-release / vapour pressure: the cavitation floor [Pa absolute].
    pub air_release_pressure: f64,
    /// Atmospheric pressure [Pa absolute].
    pub atmospheric_pressure: f64,
}

impl Default for FluidConfig {
    fn default() -> Self {
        Self {
            density: 965.0,
            kinematic_viscosity: 3.0e-5,
            bulk_modulus: 1.0e9,
            wall_bulk_modulus: 1.0e10,
            air_fraction: 0.005,
            air_release_pressure: 1.0e4,
            atmospheric_pressure: 101_325.0,
        }
    }
}

impl FluidConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive_at_most(
            "hydraulics.fluid.density",
            self.density,
            2000.0,
            "(0, 2000] kg/m^3",
        )?;
        within(
            "hydraulics.fluid.kinematic_viscosity",
            self.kinematic_viscosity,
            0.0,
            0.01,
            "[0, 0.01] m^2/s",
        )?;
        positive_at_most(
            "hydraulics.fluid.bulk_modulus",
            self.bulk_modulus,
            1e10,
            "(0, 1e10] Pa",
        )?;
        positive_at_most(
            "hydraulics.fluid.wall_bulk_modulus",
            self.wall_bulk_modulus,
            1e12,
            "(0, 1e12] Pa",
        )?;
        if !(0.0..0.5).contains(&self.air_fraction) {
            return Err(ConfigError::OutOfRange {
                field: "hydraulics.fluid.air_fraction".into(),
                value: self.air_fraction,
                accepted: "[0, 0.5)",
            });
        }
        positive(
            "hydraulics.fluid.air_release_pressure",
            self.air_release_pressure,
        )?;
        positive_at_most(
            "hydraulics.fluid.atmospheric_pressure",
            self.atmospheric_pressure,
            2e5,
            "(0, 2e5] Pa",
        )?;
        if self.air_release_pressure >= self.atmospheric_pressure {
            return Err(ConfigError::OutOfRange {
                field: "hydraulics.fluid.air_release_pressure".into(),
                value: self.air_release_pressure,
                accepted: "below atmospheric_pressure",
            });
        }
        Ok(())
    }

    /// Dynamic viscosity `μ = ρ ν` [Pa·s].
    pub fn dynamic_viscosity(&self) -> f64 {
        self.density * self.kinematic_viscosity
    }
}

/// The pressure–free-volume law of one node (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NodeLaw {
    /// Liquid + wall compliance `C` [m³/Pa].
    pub compliance: f64,
    /// Entrained-air constant `K = p V_air` [Pa·m³].
    pub air: f64,
    /// Accumulator shell volume [m³] (0 without accumulator).
    pub acc_volume: f64,
    /// Accumulator gas precharge pressure [Pa].
    pub acc_precharge: f64,
    /// Polytropic index `n` of the accumulator gas [–].
    pub acc_index: f64,
    /// Free volume [m³] at which the gas reaches its precharge (membrane leaves its stop).
    pub phi_precharge: f64,
    /// Cavitation floor [Pa].
    pub floor: f64,
    /// Atmospheric pressure [Pa].
    pub p_atm: f64,
}

/// Positive root of `C p² + b p − K = 0` without cancellation [Pa].
#[inline]
fn quadratic_root(c: f64, b: f64, k: f64) -> f64 {
    if k == 0.0 {
        return (-b / c).max(0.0);
    }
    let disc = (b * b + 4.0 * c * k).sqrt();
    if b > 0.0 {
        2.0 * k / (b + disc)
    } else {
        (disc - b) / (2.0 * c)
    }
}

impl NodeLaw {
    /// Builds the law of a node of nominal volume `v_nom` [m³] with an accumulator of shell
    /// volume `acc_volume` [m³] (0 for none), precharge `acc_precharge` [Pa] and polytropic
    /// index `acc_index` [–].
    pub fn new(
        fluid: &FluidConfig,
        v_nom: f64,
        acc_volume: f64,
        acc_precharge: f64,
        acc_index: f64,
    ) -> Self {
        let mut law = Self {
            compliance: v_nom * (1.0 / fluid.bulk_modulus + 1.0 / fluid.wall_bulk_modulus),
            air: fluid.air_fraction * v_nom * fluid.atmospheric_pressure,
            acc_volume,
            acc_precharge,
            acc_index,
            phi_precharge: 0.0,
            floor: fluid.air_release_pressure,
            p_atm: fluid.atmospheric_pressure,
        };
        if acc_volume > 0.0 {
            law.phi_precharge = law.free_volume(acc_precharge);
        }
        law
    }

    /// Gas volume of the accumulator [m³] at pressure `p` [Pa]: `V_acc (p_pre/p)^(1/n)` above
    /// the precharge, the shell volume below it.
    #[inline]
    fn gas_volume(&self, p: f64) -> f64 {
        if p <= self.acc_precharge {
            self.acc_volume
        } else if self.acc_index == 1.0 {
            self.acc_volume * self.acc_precharge / p
        } else {
            self.acc_volume * (self.acc_precharge / p).powf(1.0 / self.acc_index)
        }
    }

    /// Pressure before the cavitation floor [Pa] at free volume `phi` [m³].
    #[inline]
    fn raw_pressure(&self, phi: f64) -> f64 {
        let c = self.compliance;
        let b = phi - c * self.p_atm;
        if self.acc_volume <= 0.0 {
            return quadratic_root(c, b, self.air);
        }
        if phi > self.phi_precharge {
            // membrane on its stop: the shell volume is gas at any pressure below the precharge
            return quadratic_root(c, b - self.acc_volume, self.air);
        }
        let isothermal = quadratic_root(c, b, self.air + self.acc_volume * self.acc_precharge);
        if self.acc_index == 1.0 {
            return isothermal;
        }
        // Newton on f(p) = K/p + V_gas(p) − C (p − p_atm) − φ, convex and decreasing. Start:
        // the gas volume that the isothermal root leaves beside air and liquid, inverted through
        // the polytropic law, then that split once more at the pressure it gives. Each split is
        // a fixed-point step of contraction n p (K/p² + C) / V_gas (≈ 4e-8 for an accumulator
        // at 2 MPa), so the second pressure is already close; its gas volume is known exactly,
        // so a Newton step from it needs no power. Newton's error after a step s is at most
        // |f''/2f'| s² ≤ s²/p here, so a step below 1e-6 p leaves under 1e-12 p. Otherwise the
        // iteration goes on: from the right of the root one step lands left of it (the tangent
        // of a convex function lies below it); from the left the iterates rise monotonically;
        // never below the precharge, where f ≥ 0.
        let split = |p: f64| phi - (self.air / p - c * (p - self.p_atm));
        let from_gas = |gas: f64| {
            (self.acc_precharge * (self.acc_volume / gas).powf(self.acc_index))
                .max(self.acc_precharge)
        };
        let mut p = isothermal;
        let gas = split(isothermal);
        if gas > 0.0 {
            let first = from_gas(gas);
            let gas = split(first);
            if gas > 0.0 {
                let second = from_gas(gas);
                // the gas volume at `second` is `gas`, or the shell where the stop clamped it
                let gas = gas.min(self.acc_volume);
                let f = self.air / second + gas - c * (second - self.p_atm) - phi;
                let slope = self.air / (second * second) + gas / (self.acc_index * second) + c;
                let step = f / slope;
                p = (second + step).max(self.acc_precharge);
                if step.abs() <= 1e-6 * p {
                    return p;
                }
            } else {
                p = first;
            }
        }
        p = p.max(self.acc_precharge);
        for _ in 0..50 {
            let gas = self.gas_volume(p);
            let f = self.air / p + gas - c * (p - self.p_atm) - phi;
            let slope = self.air / (p * p) + gas / (self.acc_index * p) + c;
            let step = f / slope;
            p = (p + step).max(self.acc_precharge);
            if step.abs() <= 1e-9 * p {
                break;
            }
        }
        p
    }

    /// Absolute pressure [Pa] at free volume `phi` [m³], never below the floor; the flag says
    /// whether the node is cavitated (holds a cavity at the floor pressure).
    #[inline]
    pub fn pressure(&self, phi: f64) -> (f64, bool) {
        let p = self.raw_pressure(phi);
        if p < self.floor {
            (self.floor, true)
        } else {
            (p, false)
        }
    }

    /// Free volume [m³] at which the node has pressure `p` [Pa] (inverse of the law, p ≥ floor).
    pub fn free_volume(&self, p: f64) -> f64 {
        let gas = if self.acc_volume > 0.0 {
            self.gas_volume(p)
        } else {
            0.0
        };
        self.air / p + gas - self.compliance * (p - self.p_atm)
    }

    /// Tangent compliance `−dφ/dp` [m³/Pa] at pressure `p` (for the linear model): air
    /// `K/p²`, gas `V_gas/(n p)` above the precharge, liquid and walls `C`.
    pub fn tangent_compliance(&self, p: f64) -> f64 {
        let gas = if self.acc_volume > 0.0 && p >= self.acc_precharge {
            self.gas_volume(p) / (self.acc_index * p)
        } else {
            0.0
        };
        self.air / (p * p) + gas + self.compliance
    }

    /// Energy of the accumulator gas branch [J] up to a constant, `∫ (p − p_atm) dV_gas`
    /// written in `p` (p ≥ p_pre): `g (ln p + p_atm/p)` with `g = V_acc p_pre` for `n = 1`,
    /// else `V_acc p_pre^(1/n) p^((n−1)/n) / (n − 1) + p_atm V_gas(p)`.
    fn gas_energy(&self, p: f64) -> f64 {
        let pa = self.p_atm;
        if self.acc_index == 1.0 {
            self.acc_volume * self.acc_precharge * (p.ln() + pa / p)
        } else {
            let n = self.acc_index;
            let gas = self.gas_volume(p);
            // V_acc p_pre^(1/n) p^((n−1)/n) = V_gas(p) · p
            gas * p / (n - 1.0) + pa * gas
        }
    }

    /// Stored energy `Ψ(φ)` [J] up to a constant, with `dΨ/dφ = −(p − p_atm)`.
    pub fn energy(&self, phi: f64) -> f64 {
        let (p, cavitated) = self.pressure(phi);
        let pa = self.p_atm;
        let at = |p: f64| {
            // below the precharge the gas volume is fixed, its energy that at the precharge
            let gas = if self.acc_volume > 0.0 {
                self.gas_energy(p.max(self.acc_precharge))
            } else {
                0.0
            };
            self.air * (p.ln() + pa / p) + self.compliance * (0.5 * p * p - pa * p) + gas
        };
        if cavitated {
            let phi_floor = self.free_volume(self.floor);
            at(self.floor) - (self.floor - pa) * (phi - phi_floor)
        } else {
            at(p)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Laws without accumulator, with an isothermal and with an adiabatic (n = 1.4) one.
    fn laws() -> [NodeLaw; 3] {
        let f = FluidConfig::default();
        [
            NodeLaw::new(&f, 1.5e-4, 0.0, 0.0, 1.0),
            NodeLaw::new(&f, 1.5e-4, 5.0e-4, 1.5e6, 1.0),
            NodeLaw::new(&f, 1.5e-4, 5.0e-4, 1.5e6, 1.4),
        ]
    }

    fn law(acc: bool) -> NodeLaw {
        laws()[usize::from(acc)]
    }

    #[test]
    fn pressure_inverts_the_free_volume_law_on_every_branch() {
        for l in laws() {
            let acc = l.acc_index;
            for p in [
                2.0e4, 1.0e5, 1.0e6, 1.49e6, 1.51e6, 1.6e6, 2.0e6, 5.0e6, 2.0e7, 1.0e8,
            ] {
                let (back, cav) = l.pressure(l.free_volume(p));
                // closed-form roots and the polytropic solve (error ≤ 1e-12 p by its Newton
                // bound) leave rounding only: 1e-11 is the bound plus the free volume's rounding
                assert!(
                    ((back - p) / p).abs() < 1e-11,
                    "acc={acc} p={p} back={back}"
                );
                assert!(!cav);
            }
        }
    }

    #[test]
    fn pressure_never_falls_below_the_floor() {
        let l = law(false);
        for phi in [1e-6, 1e-5, 1e-4, 1e-2, 1.0] {
            let (p, _) = l.pressure(phi);
            assert!(p >= l.floor);
        }
        assert!(l.pressure(1e-2).1, "large free volume is a cavity");
    }

    #[test]
    fn adiabatic_gas_is_stiffer_than_isothermal_by_its_index() {
        let [_, iso, adi] = laws();
        let p = 2.0e6;
        let gas = |l: &NodeLaw| l.tangent_compliance(p) - l.air / (p * p) - l.compliance;
        // V_gas(p)/(n p): compressed from the same precharge the adiabatic gas keeps more volume
        // (0.75^(1/1.4) = 0.814 against 0.75 of the shell) but divides by n = 1.4
        assert!((adi.gas_volume(p) / adi.acc_volume - 0.75_f64.powf(1.0 / 1.4)).abs() < 1e-12);
        let expected = iso.gas_volume(p) / adi.gas_volume(p) * 1.4;
        // both sides are the same closed forms: rounding only
        assert!((gas(&iso) / gas(&adi) / expected - 1.0).abs() < 1e-12);
        assert!(gas(&iso) > 1.25 * gas(&adi), "the adiabatic gas is stiffer");
    }

    #[test]
    fn energy_derivative_is_minus_gauge_pressure() {
        for l in laws() {
            let acc = l.acc_index;
            for p in [5.0e3, 5.0e4, 1.0e5, 1.0e6, 3.0e6] {
                let phi = if p < l.floor {
                    l.free_volume(l.floor) * 1.5
                } else {
                    l.free_volume(p)
                };
                // h: small against the curvature, large against the rounding of Ψ (~1e4 J)
                let h = 1e-10;
                let d = (l.energy(phi + h) - l.energy(phi - h)) / (2.0 * h);
                let (pp, _) = l.pressure(phi);
                // central difference: rounding 1e4 J · 1e-16 / 1e-10 ≈ 1e-2 Pa, well inside 1e-5
                assert!(
                    ((d + (pp - l.p_atm)) / pp).abs() < 1e-5,
                    "acc={acc} p={pp}: dΨ/dφ={d}"
                );
            }
        }
    }
}
