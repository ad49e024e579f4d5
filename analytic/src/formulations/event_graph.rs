//! A timed Petri net of the event-graph kind, simulated token by token; the bus network of
//! exercise 1.19 derived from its max-plus matrix.
//!
//! A *place* joins one upstream transition to one downstream transition, holds tokens (buses)
//! and has a holding time (a line's transit time): a token deposited at time `t` may leave at
//! `t + holding`. A *transition* (a station) is crossed when every upstream place holds a
//! token that has waited long enough; crossing takes one token (the oldest) from each upstream
//! place and puts one, stamped with the crossing time, in each downstream place. Transitions
//! fire as early as they can.
//!
//! [`TimedEventGraph::from_matrix`] derives the net from a max-plus matrix `A`: one place
//! from `t_j` to `t_i` with holding time `a_ij` and one token for every entry `a_ij ≠ ε` —
//! for the book's `A = [[2, 5], [3, 3]]` the four lines `p₁ … p₄` of Figure 1.16. No max-plus
//! product is used: the crossing times come out of the token game.
//!
//! One tick of [`TokenSimulator`] is one event: every transition crosses once more, in the
//! order of the times at which they become enabled. The book state `x_i(k)` is the time of
//! the latest crossing of `t_i`. Places have one consumer each (an event graph has no
//! conflicts), so the order in which independent crossings are simulated does not change any
//! crossing time.

use crate::stepper::Clock;
use std::collections::VecDeque;

use crate::error::StepError;
use crate::maxplus::{EPSILON, Matrix};
use crate::stepper::Stepper;

/// A place: upstream and downstream transition (0-based), holding time, initial tokens.
#[derive(Debug, Clone, PartialEq)]
pub struct Place {
    pub from: usize,
    pub to: usize,
    pub holding: f64,
    pub tokens: usize,
}

/// Transitions and the places between them.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedEventGraph {
    pub transitions: usize,
    pub places: Vec<Place>,
}

/// Why a net cannot be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NetError {
    /// A transition with no upstream place would fire infinitely often at once.
    #[error("transition t{0} has no upstream place (a row of ε in A)")]
    NoUpstream(usize),
}

impl TimedEventGraph {
    /// The net of `x(k+1) = A ⊗ x(k)`: a place `t_j → t_i` of holding time `a_ij` with one
    /// token for every `a_ij ≠ ε`, in row-major order (`p₁ = a₁₁`, `p₂ = a₁₂`, …).
    pub fn from_matrix(a: &Matrix) -> Result<Self, NetError> {
        let n = a.n();
        let mut places = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let holding = a.get(i, j);
                if holding != EPSILON {
                    places.push(Place {
                        from: j,
                        to: i,
                        holding,
                        tokens: 1,
                    });
                }
            }
        }
        let graph = TimedEventGraph {
            transitions: n,
            places,
        };
        match (0..n).find(|&t| graph.upstream(t).next().is_none()) {
            Some(t) => Err(NetError::NoUpstream(t + 1)),
            None => Ok(graph),
        }
    }

    /// Indices of the places upstream of transition `t`.
    pub fn upstream(&self, t: usize) -> impl Iterator<Item = usize> + '_ {
        self.places
            .iter()
            .enumerate()
            .filter(move |(_, p)| p.to == t)
            .map(|(i, _)| i)
    }

    /// Indices of the places downstream of transition `t`.
    pub fn downstream(&self, t: usize) -> impl Iterator<Item = usize> + '_ {
        self.places
            .iter()
            .enumerate()
            .filter(move |(_, p)| p.from == t)
            .map(|(i, _)| i)
    }
}

/// The token game of a [`TimedEventGraph`], one crossing of every transition per tick.
#[derive(Debug, Clone)]
pub struct TokenSimulator {
    net: TimedEventGraph,
    /// Deposit times of the tokens in each place, oldest first.
    tokens: Vec<VecDeque<f64>>,
    /// Time of the latest crossing of each transition.
    last: Vec<f64>,
    /// Crossings of each transition since the reset.
    crossings: Vec<u64>,
    clock: Clock,
}

impl TokenSimulator {
    /// A simulator of `net`; [`Stepper::reset`] places the tokens.
    pub fn new(net: TimedEventGraph) -> Self {
        let (p, t) = (net.places.len(), net.transitions);
        TokenSimulator {
            net,
            tokens: vec![VecDeque::new(); p],
            last: vec![0.0; t],
            crossings: vec![0; t],
            clock: Clock::new(0.0, 1.0),
        }
    }

    /// The net.
    pub fn net(&self) -> &TimedEventGraph {
        &self.net
    }

    /// When transition `t` can next be crossed: the latest time at which the oldest token of
    /// each upstream place has waited its holding time; `None` while a place is empty.
    fn enabled_at(&self, t: usize) -> Option<f64> {
        self.net.upstream(t).try_fold(EPSILON, |at: f64, p| {
            let deposited = *self.tokens[p].front()?;
            Some(at.max(deposited + self.net.places[p].holding))
        })
    }
}

impl Stepper for TokenSimulator {
    /// Every transition `t_j` has just been crossed at `x_j`: each place holds its initial
    /// tokens, deposited at the crossing time of its upstream transition.
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        for (queue, place) in self.tokens.iter_mut().zip(&self.net.places) {
            queue.clear();
            queue.extend(std::iter::repeat_n(x[place.from], place.tokens));
        }
        self.last.copy_from_slice(x);
        self.crossings.fill(0);
        self.clock = Clock::new(t, 1.0);
        Ok(())
    }

    /// One event: every transition crosses once more, earliest first.
    fn step(&mut self, _u: &[f64]) -> Result<(), StepError> {
        let round = self.clock.ticks() + 1;
        loop {
            let next = (0..self.net.transitions)
                .filter(|&t| self.crossings[t] < round)
                .filter_map(|t| self.enabled_at(t).map(|at| (at, t)))
                .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let Some((at, t)) = next else {
                break;
            };
            for p in self.net.upstream(t).collect::<Vec<_>>() {
                self.tokens[p].pop_front();
            }
            for p in self.net.downstream(t).collect::<Vec<_>>() {
                self.tokens[p].push_back(at);
            }
            self.last[t] = at;
            self.crossings[t] += 1;
        }
        self.clock.tick();
        match self.crossings.iter().position(|&c| c < round) {
            // Only a net with an empty upstream place can get here: the token game is dead.
            Some(t) => Err(StepError::LeftDomain {
                t: self.time(),
                reason: format!("transition t{} can no longer be crossed (dead net)", t + 1),
            }),
            None => Ok(()),
        }
    }

    fn state(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.last);
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn book() -> TimedEventGraph {
        TimedEventGraph::from_matrix(&Matrix::new(&[&[2.0, 5.0], &[3.0, 3.0]]).unwrap()).unwrap()
    }

    #[test]
    fn the_bus_net_has_four_lines_and_four_buses() {
        let net = book();
        let lines: Vec<(usize, usize, f64)> = net
            .places
            .iter()
            .map(|p| (p.from, p.to, p.holding))
            .collect();
        // p₁ = t₁ → t₁ (2), p₂ = t₂ → t₁ (5), p₃ = t₁ → t₂ (3), p₄ = t₂ → t₂ (3).
        assert_eq!(lines, [(0, 0, 2.0), (1, 0, 5.0), (0, 1, 3.0), (1, 1, 3.0)]);
        assert_eq!(net.places.iter().map(|p| p.tokens).sum::<usize>(), 4);
    }

    #[test]
    fn the_token_game_reproduces_table_1_2() {
        let mut sim = TokenSimulator::new(book());
        sim.reset(0.0, &[0.0, 0.0]).unwrap();
        let mut x = [0.0; 2];
        let mut x1 = vec![0.0];
        let mut x2 = vec![0.0];
        for _ in 0..4 {
            sim.step(&[]).unwrap();
            sim.state(&mut x);
            x1.push(x[0]);
            x2.push(x[1]);
        }
        assert_eq!(x1, [0.0, 5.0, 8.0, 13.0, 16.0]);
        assert_eq!(x2, [0.0, 3.0, 8.0, 11.0, 16.0]);
        // Every place holds its one bus again.
        assert!(sim.tokens.iter().all(|q| q.len() == 1));
    }

    #[test]
    fn agrees_with_the_max_plus_product_on_a_larger_net() {
        let e = EPSILON;
        let a = Matrix::new(&[
            &[e, 4.0, e, 1.5],
            &[2.0, e, 7.0, e],
            &[e, 3.0, 0.5, e],
            &[6.0, e, e, 2.0],
        ])
        .unwrap();
        let mut sim = TokenSimulator::new(TimedEventGraph::from_matrix(&a).unwrap());
        let mut x = vec![1.0, -3.0, 0.25, 10.0];
        sim.reset(0.0, &x).unwrap();
        let mut got = vec![0.0; 4];
        for _ in 0..30 {
            x = a.mul_vec(&x);
            sim.step(&[]).unwrap();
            sim.state(&mut got);
            assert_eq!(got, x);
        }
    }

    #[test]
    fn a_transition_without_upstream_place_is_refused() {
        let a = Matrix::new(&[&[1.0, 2.0], &[EPSILON, EPSILON]]).unwrap();
        assert_eq!(
            TimedEventGraph::from_matrix(&a),
            Err(NetError::NoUpstream(2))
        );
    }
}
