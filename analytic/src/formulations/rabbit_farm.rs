//! The rabbit farm of exercise 1.18, couple by couple.
//!
//! Every couple is a record with its year of birth. In a given year a couple is *newborn* (N)
//! the year it is born and *adult* — fertile — (A) every year after; each year every fertile
//! couple gives birth to one new couple. Nothing of the state equations is used: the farm
//! counts its register, and the book's state is read back as `x₁` = couples born this year,
//! `x₂` = the others. Because couples never die and a stage depends only on age, the register
//! also gives the farm's whole history: [`RabbitFarm::table`] is the book's Table 1.1.
//!
//! Counts are exact (integers). The register holds at most [`RabbitFarm::CAPACITY`] couples:
//! a year that would need more is reported as [`StepError::Overflow`] with its `k`, never
//! truncated.

use crate::error::StepError;
use crate::stepper::Clock;
use crate::stepper::Stepper;
use crate::systems::fibonacci::counts;

/// The stage of a couple in a year.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Born this year (N).
    Newborn,
    /// Fertile: born in an earlier year (A).
    Adult,
}

impl Stage {
    /// The book's letter.
    pub fn letter(self) -> &'static str {
        match self {
            Stage::Newborn => "N",
            Stage::Adult => "A",
        }
    }
}

/// One couple of rabbits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Couple {
    /// Year of birth (a fertile couple present when the farm is set up is given the year
    /// before).
    pub born: i64,
}

impl Couple {
    /// Its stage in `year`; `None` before its birth.
    pub fn stage(self, year: i64) -> Option<Stage> {
        match year.cmp(&self.born) {
            std::cmp::Ordering::Less => None,
            std::cmp::Ordering::Equal => Some(Stage::Newborn),
            std::cmp::Ordering::Greater => Some(Stage::Adult),
        }
    }
}

/// The farm: its register of couples, in order of birth, and the current year.
#[derive(Debug, Clone)]
pub struct RabbitFarm {
    couples: Vec<Couple>,
    /// The current year: the event number `k` of the run.
    year: i64,
    clock: Clock,
}

impl Default for RabbitFarm {
    fn default() -> Self {
        Self::new()
    }
}

impl RabbitFarm {
    /// The most couples the register holds: 2^22 = 4 194 304 (32 MiB of records); the
    /// Fibonacci numbers pass it at y(33) = F(34) = 5 702 887.
    pub const CAPACITY: usize = 1 << 22;

    /// An empty farm at year 0; [`Stepper::reset`] stocks it.
    pub fn new() -> Self {
        RabbitFarm {
            couples: Vec::new(),
            year: 0,
            clock: Clock::new(0.0, 1.0),
        }
    }

    /// The register, in order of birth.
    pub fn couples(&self) -> &[Couple] {
        &self.couples
    }

    /// The current year.
    pub fn year(&self) -> i64 {
        self.year
    }

    /// `(newborn, fertile)` couples this year, counted one by one.
    pub fn census(&self) -> (u64, u64) {
        self.couples
            .iter()
            .fold((0, 0), |(n, a), c| match c.stage(self.year) {
                Some(Stage::Newborn) => (n + 1, a),
                Some(Stage::Adult) => (n, a + 1),
                None => (n, a),
            })
    }

    /// The farm's history as the book's Table 1.1: one row per couple in order of birth, one
    /// column per year from `first` to the current year, each cell `"N"`, `"A"` or `""`
    /// (not born yet).
    pub fn table(&self, first: i64) -> Vec<Vec<&'static str>> {
        self.couples
            .iter()
            .map(|c| {
                (first..=self.year)
                    .map(|y| c.stage(y).map_or("", Stage::letter))
                    .collect()
            })
            .collect()
    }
}

impl Stepper for RabbitFarm {
    /// Stocks the farm with `x₁` newborn couples (born this year) and `x₂` fertile ones.
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        let [newborn, adult] = counts(t, x)?;
        let year = t.round() as i64;
        let total = newborn + adult;
        if total > Self::CAPACITY as u64 {
            return Err(StepError::Overflow {
                k: year.max(0) as u64,
                reason: format!(
                    "{total} couples: the register holds at most {} individual couples",
                    Self::CAPACITY
                ),
            });
        }
        self.clock = Clock::new(t, 1.0);
        self.year = year;
        self.couples.clear();
        let adults = std::iter::repeat_n(
            Couple {
                born: self.year - 1,
            },
            adult as usize,
        );
        let newborns = std::iter::repeat_n(Couple { born: self.year }, newborn as usize);
        self.couples.extend(adults.chain(newborns));
        Ok(())
    }

    /// One year: every fertile couple gives birth to one couple.
    fn step(&mut self, _u: &[f64]) -> Result<(), StepError> {
        let births = self
            .couples
            .iter()
            .filter(|c| c.stage(self.year) == Some(Stage::Adult))
            .count();
        let total = self.couples.len() + births;
        if total > Self::CAPACITY {
            return Err(StepError::Overflow {
                k: (self.year + 1).max(0) as u64,
                reason: format!(
                    "{total} couples in year {}: the register holds at most {} individual \
                     couples",
                    self.year + 1,
                    Self::CAPACITY
                ),
            });
        }
        let born = self.year + 1;
        self.couples
            .extend(std::iter::repeat_n(Couple { born }, births));
        self.year = born;
        self.clock.tick();
        Ok(())
    }

    fn state(&self, x: &mut [f64]) {
        let (newborn, adult) = self.census();
        // Exact: the register never exceeds 2^22 couples.
        x[0] = newborn as f64;
        x[1] = adult as f64;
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

    #[test]
    fn reproduces_table_1_1() {
        // The book's Table 1.1 (k = 0 … 4), one row per couple.
        let book: [[&str; 5]; 5] = [
            ["N", "A", "A", "A", "A"],
            ["", "", "N", "A", "A"],
            ["", "", "", "N", "A"],
            ["", "", "", "", "N"],
            ["", "", "", "", "N"],
        ];
        let mut farm = RabbitFarm::new();
        farm.reset(0.0, &[1.0, 0.0]).unwrap();
        for _ in 0..4 {
            farm.step(&[]).unwrap();
        }
        let table = farm.table(0);
        assert_eq!(table.len(), 5);
        for (row, expected) in table.iter().zip(book) {
            assert_eq!(row.as_slice(), expected.as_slice());
        }
        assert_eq!(farm.census(), (2, 3));
    }

    #[test]
    fn counts_the_fibonacci_numbers_and_stops_at_its_capacity() {
        let mut farm = RabbitFarm::new();
        farm.reset(0.0, &[1.0, 0.0]).unwrap();
        let (mut a, mut b) = (1u64, 0u64);
        let mut x = [0.0; 2];
        for k in 1..=32u64 {
            farm.step(&[]).unwrap();
            (a, b) = (b, a + b);
            farm.state(&mut x);
            assert_eq!((x[0] as u64, x[1] as u64), (a, b), "k = {k}");
        }
        // y(33) = F(34) = 5 702 887 couples > 2^22.
        match farm.step(&[]) {
            Err(StepError::Overflow { k, .. }) => assert_eq!(k, 33),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_fraction_of_a_couple_is_refused() {
        let e = RabbitFarm::new().reset(0.0, &[0.5, 1.0]).unwrap_err();
        assert!(e.to_string().contains("x1 = 0.5"), "{e}");
    }
}
