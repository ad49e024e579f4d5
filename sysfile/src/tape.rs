//! A file's whole `f` as one straight-line program: every expression's nodes interned once
//! (common subexpressions — `sin θ` in four entries of the cart-pole — are computed once),
//! `sin` and `cos` of one argument fused into one `sin_cos`, evaluated in order into a stack
//! array. This is what brings `f` from a file within 3× of the compiled Rust model
//! (`benches/file_f.rs`).

use std::collections::HashMap;

use crate::expr::{Compiled, F1, F2, Op};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Instr {
    Const(f64),
    State(usize),
    Input(usize),
    Time,
    Un(F1, usize),
    Bin(F2, usize, usize),
    PowI(usize, i32),
    PowC(usize, f64),
    /// Writes `sin` of the slot into this slot and `cos` into the next, a [`Instr::Skip`].
    SinCos(usize),
    Skip,
}

/// Interning key: an instruction with its floats as bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Const(u64),
    State(usize),
    Input(usize),
    Time,
    Un(u8, usize),
    Bin(u8, usize, usize),
    PowI(usize, i32),
    PowC(usize, u64),
    SinCos(usize),
}

/// The slots a tape evaluates into on the stack: larger programs fall back to evaluating each
/// expression on its own (no allocation either, no sharing).
const MAX_SLOTS: usize = 512;

/// Several compiled expressions as one straight-line program.
#[derive(Debug, Clone)]
pub struct Tape {
    instrs: Vec<Instr>,
    outputs: Vec<usize>,
    /// The expressions themselves, for programs longer than the stack slots.
    exprs: Vec<Compiled>,
}

struct Builder {
    instrs: Vec<Instr>,
    seen: HashMap<Key, usize>,
}

impl Builder {
    fn intern(&mut self, key: Key, instr: Instr) -> usize {
        if let Some(&s) = self.seen.get(&key) {
            return s;
        }
        let s = self.instrs.len();
        self.instrs.push(instr);
        if matches!(instr, Instr::SinCos(_)) {
            self.instrs.push(Instr::Skip);
        }
        self.seen.insert(key, s);
        s
    }

    fn node(&mut self, e: &Compiled, i: usize) -> usize {
        match e.ops()[i] {
            Op::Const(v) => self.intern(Key::Const(v.to_bits()), Instr::Const(v)),
            Op::State(k) => self.intern(Key::State(k), Instr::State(k)),
            Op::Input(k) => self.intern(Key::Input(k), Instr::Input(k)),
            Op::Time => self.intern(Key::Time, Instr::Time),
            Op::Un(f @ (F1::Sin | F1::Cos), a) => {
                let a = self.node(e, a);
                let s = self.intern(Key::SinCos(a), Instr::SinCos(a));
                if f == F1::Sin { s } else { s + 1 }
            }
            Op::Un(f, a) => {
                let a = self.node(e, a);
                self.intern(Key::Un(f as u8, a), Instr::Un(f, a))
            }
            Op::Bin(f, a, b) => {
                let (a, b) = (self.node(e, a), self.node(e, b));
                self.intern(Key::Bin(f as u8, a, b), Instr::Bin(f, a, b))
            }
            Op::PowI(a, n) => {
                let a = self.node(e, a);
                self.intern(Key::PowI(a, n), Instr::PowI(a, n))
            }
            Op::PowC(a, c) => {
                let a = self.node(e, a);
                self.intern(Key::PowC(a, c.to_bits()), Instr::PowC(a, c))
            }
        }
    }
}

impl Tape {
    /// One program computing every expression of `exprs`.
    pub fn new(exprs: &[Compiled]) -> Tape {
        let mut b = Builder {
            instrs: Vec::new(),
            seen: HashMap::new(),
        };
        let outputs: Vec<usize> = exprs.iter().map(|e| b.node(e, e.ops().len() - 1)).collect();
        let mut instrs = b.instrs;
        // Fuse sin and cos only where both are used: Rust's `sin_cos` is two calls.
        let mut used = vec![false; instrs.len()];
        for ins in &instrs {
            match *ins {
                Instr::Un(_, a) | Instr::PowI(a, _) | Instr::PowC(a, _) | Instr::SinCos(a) => {
                    used[a] = true
                }
                Instr::Bin(_, a, b) => {
                    used[a] = true;
                    used[b] = true;
                }
                _ => {}
            }
        }
        for &o in &outputs {
            used[o] = true;
        }
        for i in 0..instrs.len() {
            if let Instr::SinCos(a) = instrs[i] {
                match (used[i], used[i + 1]) {
                    (true, false) => instrs[i] = Instr::Un(F1::Sin, a),
                    (false, true) => {
                        instrs[i] = Instr::Skip;
                        instrs[i + 1] = Instr::Un(F1::Cos, a);
                    }
                    _ => {}
                }
            }
        }
        Tape {
            instrs,
            outputs,
            exprs: exprs.to_vec(),
        }
    }

    /// Number of instructions.
    pub fn len(&self) -> usize {
        self.instrs.len()
    }

    /// No instructions (no expressions).
    pub fn is_empty(&self) -> bool {
        self.instrs.is_empty()
    }

    /// `out[k]` = expression `k` at `(x, u, t)`. Allocates nothing.
    #[inline]
    pub fn eval(&self, x: &[f64], u: &[f64], t: f64, out: &mut [f64]) {
        // The stack array is zeroed on every call: sized to the program, not to the limit.
        match self.instrs.len() {
            0..=16 => self.run::<16>(x, u, t, out),
            17..=24 => self.run::<24>(x, u, t, out),
            25..=32 => self.run::<32>(x, u, t, out),
            33..=48 => self.run::<48>(x, u, t, out),
            49..=64 => self.run::<64>(x, u, t, out),
            65..=96 => self.run::<96>(x, u, t, out),
            97..=128 => self.run::<128>(x, u, t, out),
            129..=256 => self.run::<256>(x, u, t, out),
            257..=MAX_SLOTS => self.run::<MAX_SLOTS>(x, u, t, out),
            _ => {
                for (o, e) in out.iter_mut().zip(&self.exprs) {
                    *o = e.eval(x, u, t);
                }
            }
        }
    }

    #[inline]
    fn run<const K: usize>(&self, x: &[f64], u: &[f64], t: f64, out: &mut [f64]) {
        let mut s = [0.0f64; K];
        for (i, ins) in self.instrs.iter().enumerate() {
            s[i] = match *ins {
                Instr::Const(v) => v,
                Instr::State(k) => x[k],
                Instr::Input(k) => u[k],
                Instr::Time => t,
                Instr::Un(f, a) => crate::expr::apply1(f, s[a]),
                Instr::Bin(f, a, b) => crate::expr::apply2(f, s[a], s[b]),
                Instr::PowI(a, n) => s[a].powi(n),
                Instr::PowC(a, c) => s[a].powf(c),
                Instr::SinCos(a) => {
                    let (sin, cos) = s[a].sin_cos();
                    s[i + 1] = cos;
                    sin
                }
                Instr::Skip => continue,
            };
        }
        for (o, &k) in out.iter_mut().zip(&self.outputs) {
            *o = s[k];
        }
    }
}
