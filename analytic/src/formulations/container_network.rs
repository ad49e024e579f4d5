//! A generic network of water containers, described as data: containers (with their
//! cross-sections), canals between two containers, outlets to the outside and inflows driven
//! by the inputs. Each canal carries Torricelli's flow from its higher to its lower side,
//! `a·√(2g·Δh)` with `Δh ≥ 0` the difference of levels; each outlet `a·√(2g·h)`. A container's
//! volume changes by what flows in minus what flows out — the same balance for every
//! container, written once.
//!
//! The book's three containers (exercise 1.16) are [`ContainerNetwork::three_containers`]:
//! containers 1, 2, 3 of 1 m², canals 1–2 and 2–3, outlets at 1 and 3, inflows `u₁ → 1` and
//! `u₂ → 3`.
//!
//! [`NetworkStepper`] integrates a network by explicit Euler at `dt/substeps` (the class of the
//! harness's same-class integrator for a model without positions) — with one addition that
//! only a formulation acting on the step can make: a container never gives more water than it
//! holds. When the flows out of a container over a substep exceed its content, they are all
//! scaled down to empty it exactly (a flux limiter); otherwise the step is plain explicit
//! Euler. Heights stay ≥ 0, an emptying container reaches 0 and stays there, and water is
//! conserved: the stepper reports the volume balance `|V(t) − V(0) − ∫(in − out) dt|` as its
//! constraint residual.

use crate::error::StepError;
use crate::stepper::Clock;
use crate::stepper::Stepper;
use crate::systems::three_tanks::EMPTY;

/// A container: its name and horizontal cross-section, m².
#[derive(Debug, Clone, PartialEq)]
pub struct Container {
    pub name: &'static str,
    pub area: f64,
}

/// A canal of section `section` (m²) between two containers (indices); water flows from the
/// higher level to the lower.
#[derive(Debug, Clone, PartialEq)]
pub struct Canal {
    pub between: (usize, usize),
    pub section: f64,
}

/// An outlet of section `section` (m²) from a container to the outside (atmospheric pressure).
#[derive(Debug, Clone, PartialEq)]
pub struct Outlet {
    pub container: usize,
    pub section: f64,
}

/// Input `input` (a volumetric flow, m³/s) poured into container `container`.
#[derive(Debug, Clone, PartialEq)]
pub struct Inflow {
    pub input: usize,
    pub container: usize,
}

/// Containers joined by canals, with outlets and inflows.
#[derive(Debug, Clone, PartialEq)]
pub struct ContainerNetwork {
    pub containers: Vec<Container>,
    pub canals: Vec<Canal>,
    pub outlets: Vec<Outlet>,
    pub inflows: Vec<Inflow>,
    /// Gravitational acceleration, m/s².
    pub g: f64,
}

/// A flow of water over a substep: `volume_rate` m³/s from container `from` to container `to`
/// (`None`: the outside).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Flow {
    from: Option<usize>,
    to: Option<usize>,
    volume_rate: f64,
}

impl ContainerNetwork {
    /// The three containers of exercise 1.16, every canal and outlet of section `a`.
    pub fn three_containers(a: f64, g: f64) -> Self {
        let container = |name| Container { name, area: 1.0 };
        ContainerNetwork {
            containers: vec![container("h1"), container("h2"), container("h3")],
            canals: vec![
                Canal {
                    between: (0, 1),
                    section: a,
                },
                Canal {
                    between: (1, 2),
                    section: a,
                },
            ],
            outlets: vec![
                Outlet {
                    container: 0,
                    section: a,
                },
                Outlet {
                    container: 2,
                    section: a,
                },
            ],
            inflows: vec![
                Inflow {
                    input: 0,
                    container: 0,
                },
                Inflow {
                    input: 1,
                    container: 2,
                },
            ],
            g,
        }
    }

    /// `√(2g·head)`: the speed of water falling `head` metres (Torricelli), 0 for no head.
    fn speed(&self, head: f64) -> f64 {
        (2.0 * self.g * head.max(0.0)).sqrt()
    }

    /// Every flow at levels `h` with inputs `u`.
    fn flows<'a>(&'a self, h: &'a [f64], u: &'a [f64]) -> impl Iterator<Item = Flow> + 'a {
        let canals = self.canals.iter().map(move |c| {
            let (i, j) = c.between;
            let (high, low) = if h[i] >= h[j] { (i, j) } else { (j, i) };
            Flow {
                from: Some(high),
                to: Some(low),
                volume_rate: c.section * self.speed(h[high] - h[low]),
            }
        });
        let outlets = self.outlets.iter().map(move |o| Flow {
            from: Some(o.container),
            to: None,
            volume_rate: o.section * self.speed(h[o.container]),
        });
        let inflows = self.inflows.iter().map(move |f| Flow {
            from: None,
            to: Some(f.container),
            volume_rate: u[f.input],
        });
        canals.chain(outlets).chain(inflows)
    }

    /// `dh_i/dt`: the net volume rate into each container over its area.
    pub fn height_rates(&self, h: &[f64], u: &[f64], dh: &mut [f64]) {
        dh.fill(0.0);
        for flow in self.flows(h, u) {
            if let Some(i) = flow.from {
                dh[i] -= flow.volume_rate;
            }
            if let Some(j) = flow.to {
                dh[j] += flow.volume_rate;
            }
        }
        for (rate, c) in dh.iter_mut().zip(&self.containers) {
            *rate /= c.area;
        }
    }

    /// Water in the network, m³.
    pub fn volume(&self, h: &[f64]) -> f64 {
        h.iter()
            .zip(&self.containers)
            .map(|(h, c)| h * c.area)
            .sum()
    }

    /// Inflow minus outflow through the network's boundary, m³/s.
    pub fn net_inflow(&self, h: &[f64], u: &[f64]) -> f64 {
        self.flows(h, u)
            .map(|f| match (f.from, f.to) {
                (None, Some(_)) => f.volume_rate,
                (Some(_), None) => -f.volume_rate,
                _ => 0.0,
            })
            .sum()
    }
}

/// A network integrated by explicit Euler with the positivity limiter (see the module doc).
#[derive(Debug, Clone)]
pub struct NetworkStepper {
    network: ContainerNetwork,
    dt: f64,
    substeps: usize,
    h: Vec<f64>,
    clock: Clock,
    /// `V(0) + ∫(in − out) dt` so far, m³.
    balance: f64,
    /// Scratch: the outflow of each container over a substep, then its limiting factor.
    factor: Vec<f64>,
}

impl NetworkStepper {
    /// `substeps` substeps of `dt / substeps` per tick.
    pub fn new(network: ContainerNetwork, dt: f64, substeps: usize) -> Self {
        let n = network.containers.len();
        NetworkStepper {
            network,
            dt,
            substeps: substeps.max(1),
            h: vec![0.0; n],
            clock: Clock::new(0.0, dt),
            balance: 0.0,
            factor: vec![0.0; n],
        }
    }

    /// One substep of length `hs`.
    fn substep(&mut self, u: &[f64], hs: f64) {
        let net = &self.network;
        let flows: Vec<Flow> = net.flows(&self.h, u).collect();
        self.factor.fill(0.0);
        for f in &flows {
            if let Some(i) = f.from {
                self.factor[i] += f.volume_rate * hs;
            }
        }
        // Factor by which container i's outflows are scaled: 1 unless they would take more
        // than the water it holds at the start of the substep; then it gives all it has.
        for (i, factor) in self.factor.iter_mut().enumerate() {
            let content = self.h[i] * net.containers[i].area;
            *factor = if *factor > content {
                content / *factor
            } else {
                1.0
            };
        }
        let n = self.h.len();
        let (mut gained, mut lost) = (vec![0.0; n], vec![0.0; n]);
        for f in &flows {
            let volume = f.volume_rate * hs * f.from.map_or(1.0, |i| self.factor[i]);
            if let Some(i) = f.from {
                lost[i] += volume;
            }
            if let Some(j) = f.to {
                gained[j] += volume;
            }
            match (f.from, f.to) {
                (None, _) => self.balance += volume,
                (_, None) => self.balance -= volume,
                _ => {}
            }
        }
        for i in 0..n {
            let area = net.containers[i].area;
            self.h[i] = if self.factor[i] < 1.0 {
                // Emptied: what is left is what came in (exactly 0 without inflow).
                gained[i] / area
            } else {
                self.h[i] + (gained[i] - lost[i]) / area
            };
        }
    }
}

impl Stepper for NetworkStepper {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        if let Some(i) = x.iter().position(|&h| h.is_nan() || h < -EMPTY) {
            return Err(StepError::LeftDomain {
                t,
                reason: format!(
                    "{} = {} must be >= 0",
                    self.network.containers[i].name, x[i]
                ),
            });
        }
        self.clock = Clock::new(t, self.dt);
        // Down to −EMPTY is the round-off of an empty container: it holds nothing.
        for (h, &x) in self.h.iter_mut().zip(x) {
            *h = x.max(0.0);
        }
        self.balance = self.network.volume(&self.h);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let hs = self.dt / self.substeps as f64;
        for _ in 0..self.substeps {
            self.substep(u, hs);
        }
        self.clock.tick();
        match self.h.iter().position(|h| !h.is_finite()) {
            Some(i) => Err(StepError::NonFinite {
                t: self.time(),
                component: self.network.containers[i].name.to_string(),
                value: self.h[i],
            }),
            None => Ok(()),
        }
    }

    fn state(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.h);
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn constraint_residual(&self) -> Option<f64> {
        Some((self.network.volume(&self.h) - self.balance).abs())
    }

    fn residual_unit(&self) -> &'static str {
        "|V(t) − V(0) − ∫(in − out) dt|, m^3"
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Vector2, Vector3};

    use super::*;
    use crate::model::Model;
    use crate::sample::SplitMix64;
    use crate::systems::three_tanks::ThreeTanks;

    #[test]
    fn the_three_containers_instance_is_the_books_f() {
        let book = ThreeTanks { a: 0.01, g: 9.81 };
        let net = ContainerNetwork::three_containers(0.01, 9.81);
        let mut rng = SplitMix64::new(16);
        let mut dh = [0.0; 3];
        for k in 0..500 {
            let mut h = [
                rng.uniform(0.0, 2.0),
                rng.uniform(0.0, 2.0),
                rng.uniform(0.0, 2.0),
            ];
            if k % 5 == 0 {
                h[1] = h[0]; // equal levels: no flow in canal 1–2
            }
            let u = [rng.uniform(0.0, 0.1), rng.uniform(0.0, 0.1)];
            net.height_rates(&h, &u, &mut dh);
            let f = book.f(0.0, &Vector3::from(h), &Vector2::from(u));
            for i in 0..3 {
                assert!(
                    (dh[i] - f[i]).abs() <= 1e-15 * (1.0 + f[i].abs()),
                    "{dh:?} vs {f} at {h:?}"
                );
            }
            let rate: f64 = dh.iter().sum();
            assert!((rate - net.net_inflow(&h, &u)).abs() < 1e-15);
        }
    }

    #[test]
    fn a_draining_network_empties_to_zero_and_conserves_water() {
        // No inflow: everything drains out; explicit Euler alone would overshoot below 0.
        let net = ContainerNetwork::three_containers(0.01, 9.81);
        let mut s = NetworkStepper::new(net, 0.5, 1);
        s.reset(0.0, &[0.3, 0.05, 0.0]).unwrap();
        let mut h = [0.0; 3];
        for _ in 0..2000 {
            s.step(&[0.0, 0.0]).unwrap();
            s.state(&mut h);
            assert!(h.iter().all(|&x| x >= 0.0), "{h:?}");
        }
        // The last drops slosh between the emptied containers, half of them leaving by the
        // outlets at each step: measured 8.7e-299 m left after 1000 s.
        assert!(
            h.iter().all(|&x| x < 1e-200),
            "not empty after 1000 s: {h:?}"
        );
        // Measured 2.8e-17 m³ (round-off of the balance); 1e-14 leaves room.
        assert!(s.constraint_residual().unwrap() < 1e-14);
    }

    #[test]
    fn without_the_limiter_the_step_is_explicit_euler() {
        let net = ContainerNetwork::three_containers(0.01, 9.81);
        let (h0, u) = ([1.0, 0.5, 0.2], [0.05, 0.02]);
        let mut s = NetworkStepper::new(net.clone(), 0.1, 1);
        s.reset(0.0, &h0).unwrap();
        s.step(&u).unwrap();
        let mut h = [0.0; 3];
        s.state(&mut h);
        let mut dh = [0.0; 3];
        net.height_rates(&h0, &u, &mut dh);
        for i in 0..3 {
            // Same sums in another order: equal to round-off.
            assert!((h[i] - (h0[i] + dh[i] * 0.1)).abs() < 1e-16, "{h:?}");
        }
    }

    #[test]
    fn negative_heights_are_refused() {
        let mut s = NetworkStepper::new(ContainerNetwork::three_containers(0.01, 9.81), 0.1, 1);
        let e = s.reset(0.0, &[0.1, -0.2, 0.0]).unwrap_err().to_string();
        assert!(e.contains("h2") && e.contains("-0.2"), "{e}");
    }
}
