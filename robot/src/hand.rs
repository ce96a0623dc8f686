//! Which hand, and a pair of values, one per hand.

use std::ops::{Index, IndexMut};

use serde::{Deserialize, Serialize};

/// One of the robot's two hands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Hand {
    /// The left hand (index 0).
    Left,
    /// The right hand (index 1).
    Right,
}

impl Hand {
    /// Both hands, left first.
    pub const BOTH: [Hand; 2] = [Hand::Left, Hand::Right];

    /// 0 for the left hand, 1 for the right.
    pub fn index(self) -> usize {
        match self {
            Hand::Left => 0,
            Hand::Right => 1,
        }
    }

    /// The other hand.
    pub fn other(self) -> Hand {
        match self {
            Hand::Left => Hand::Right,
            Hand::Right => Hand::Left,
        }
    }

    /// `left` or `right`, for messages and field paths.
    pub fn name(self) -> &'static str {
        match self {
            Hand::Left => "left",
            Hand::Right => "right",
        }
    }
}

/// One value per hand, indexable by [`Hand`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerHand<T> {
    /// The left hand's value.
    pub left: T,
    /// The right hand's value.
    pub right: T,
}

impl<T> PerHand<T> {
    /// A pair from its two values.
    pub fn new(left: T, right: T) -> Self {
        Self { left, right }
    }

    /// Both values from one function of the hand.
    pub fn from_fn(mut f: impl FnMut(Hand) -> T) -> Self {
        Self {
            left: f(Hand::Left),
            right: f(Hand::Right),
        }
    }

    /// The pair with `f` applied to each value.
    pub fn map<U>(self, mut f: impl FnMut(Hand, T) -> U) -> PerHand<U> {
        PerHand {
            left: f(Hand::Left, self.left),
            right: f(Hand::Right, self.right),
        }
    }

    /// `(hand, &value)` for both hands, left first.
    pub fn iter(&self) -> impl Iterator<Item = (Hand, &T)> {
        [(Hand::Left, &self.left), (Hand::Right, &self.right)].into_iter()
    }
}

impl<T> Index<Hand> for PerHand<T> {
    type Output = T;
    fn index(&self, hand: Hand) -> &T {
        match hand {
            Hand::Left => &self.left,
            Hand::Right => &self.right,
        }
    }
}

impl<T> IndexMut<Hand> for PerHand<T> {
    fn index_mut(&mut self, hand: Hand) -> &mut T {
        match hand {
            Hand::Left => &mut self.left,
            Hand::Right => &mut self.right,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexing_follows_the_hand() {
        let mut p = PerHand::from_fn(|h| h.index() * 10);
        assert_eq!(p[Hand::Left], 0);
        assert_eq!(p[Hand::Right], 10);
        p[Hand::Right] = 7;
        assert_eq!(p.right, 7);
        assert_eq!(Hand::Left.other(), Hand::Right);
        let names: Vec<_> = p.iter().map(|(h, _)| h.name()).collect();
        assert_eq!(names, ["left", "right"]);
    }
}
