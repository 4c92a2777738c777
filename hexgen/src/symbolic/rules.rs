//! The simplification rules by name, a set of them to switch on, and their hit counts.

use std::fmt;

use super::rewrites::REWRITES;

/// A simplification rule: a name for one or more entries of the rewrite
/// table (`rewrites.rs`, which holds each entry's pattern and its
/// precedence; [`Rule::patterns`] lists them). Constant folding and
/// canonical order are not rules: they are how constants and commutative
/// operations are represented.
///
/// Every rule assumes what the models guarantee at a valid state: no
/// operand is infinite or NaN and no divisor is zero. Where that fails the
/// rewritten graph may answer a number where `f64` answers NaN (`x·0`,
/// `x − x`, `x/x`, `0/x`); the checks of [`crate::model::Checks`] catch
/// those states before any output is used. Rules for which
/// [`Rule::keeps_rounding`] is false also change the last bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rule {
    /// A product with a zero factor is zero.
    MulZero,
    /// A factor one vanishes.
    MulOne,
    /// A factor minus one is a negation.
    MulMinusOne,
    /// A zero term vanishes.
    AddZero,
    /// A double negation vanishes.
    NegNeg,
    /// A node minus itself is zero.
    SubSelf,
    /// A division by ±1 vanishes.
    DivOne,
    /// A node over itself is one.
    DivSelf,
    /// Zero over anything is zero.
    ZeroDiv,
    /// A division by a constant is a multiplication by its reciprocal.
    DivConst,
    /// Two constants of nested sums or products meet and fold.
    ConstAssoc,
    /// Constants move out of products and quotients, where they meet and fold.
    ConstOut,
    /// Two negated factors cancel.
    NegProduct,
    /// A negated factor moves out of its product, where sums absorb it.
    NegOut,
    /// A negation next to a constant factor goes into the constant.
    NegConst,
    /// Adding a negation is a subtraction.
    AddNeg,
    /// Subtracting a negation is an addition.
    SubNeg,
    /// A negated difference is the swapped difference.
    NegSub,
    /// Subtracting a constant is adding its negation: one form for an offset.
    SubConst,
    /// Like terms are collected.
    Collect,
    /// A common constant factor is factored out.
    Factor,
    /// The root of a square is an absolute value.
    SqrtSquare,
    /// The square of a root is its radicand.
    SquareSqrt,
    /// An absolute value of what cannot be negative vanishes.
    AbsRedundant,
    /// The minimum or maximum of a node and itself is the node.
    MinMaxSelf,
}

impl Rule {
    pub const COUNT: usize = 25;

    /// Every rule, in declaration order.
    pub const ALL: [Rule; Rule::COUNT] = [
        Rule::MulZero,
        Rule::MulOne,
        Rule::MulMinusOne,
        Rule::AddZero,
        Rule::NegNeg,
        Rule::SubSelf,
        Rule::DivOne,
        Rule::DivSelf,
        Rule::ZeroDiv,
        Rule::DivConst,
        Rule::ConstAssoc,
        Rule::ConstOut,
        Rule::NegProduct,
        Rule::NegOut,
        Rule::NegConst,
        Rule::AddNeg,
        Rule::SubNeg,
        Rule::NegSub,
        Rule::SubConst,
        Rule::Collect,
        Rule::Factor,
        Rule::SqrtSquare,
        Rule::SquareSqrt,
        Rule::AbsRedundant,
        Rule::MinMaxSelf,
    ];

    /// The patterns of this rule's rewrites (`"(* 0 ?x) => 0"`, …), in
    /// precedence order; the notation is that of the rewrite table.
    pub fn patterns(self) -> impl Iterator<Item = &'static str> {
        REWRITES
            .iter()
            .filter(move |rewrite| rewrite.rule == self)
            .map(|rewrite| rewrite.pattern)
    }

    /// Whether the rewritten expression rounds exactly as the original for
    /// finite operands (up to the sign of a zero result).
    pub fn keeps_rounding(self) -> bool {
        !matches!(
            self,
            Rule::DivConst
                | Rule::ConstAssoc
                | Rule::ConstOut
                | Rule::Collect
                | Rule::Factor
                | Rule::SqrtSquare
                | Rule::SquareSqrt
        )
    }

    fn bit(self) -> u32 {
        1 << self as u32
    }
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// A set of rules a graph applies. [`Default`] is [`Rules::all`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rules(u32);

impl Rules {
    pub fn all() -> Self {
        Rule::ALL
            .iter()
            .fold(Rules::none(), |set, &rule| set.with(rule))
    }

    pub fn none() -> Self {
        Rules(0)
    }

    /// The rules that keep `f64` rounding ([`Rule::keeps_rounding`]).
    pub fn exact() -> Self {
        Rule::ALL
            .iter()
            .filter(|rule| rule.keeps_rounding())
            .fold(Rules::none(), |set, &rule| set.with(rule))
    }

    pub fn with(self, rule: Rule) -> Self {
        Rules(self.0 | rule.bit())
    }

    pub fn without(self, rule: Rule) -> Self {
        Rules(self.0 & !rule.bit())
    }

    pub fn contains(self, rule: Rule) -> bool {
        self.0 & rule.bit() != 0
    }
}

impl Default for Rules {
    fn default() -> Self {
        Rules::all()
    }
}

/// How many times each rule fired while a graph was built (a rule that
/// fires has not necessarily paid: see [`super::ablation`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RuleHits([u64; REWRITES.len()]);

impl RuleHits {
    pub(crate) fn new() -> Self {
        RuleHits([0; REWRITES.len()])
    }

    /// Counts a hit of the `index`th rewrite of the table.
    pub(crate) fn count(&mut self, index: usize) {
        self.0[index] += 1;
    }

    /// The hits of every rewrite of `rule`.
    pub fn get(&self, rule: Rule) -> u64 {
        REWRITES
            .iter()
            .zip(self.0)
            .filter(|(rewrite, _)| rewrite.rule == rule)
            .map(|(_, hits)| hits)
            .sum()
    }

    /// The hits of the `index`th rewrite of the table.
    #[cfg(test)]
    pub(crate) fn of_rewrite(&self, index: usize) -> u64 {
        self.0[index]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_lists_every_rule_once_in_order() {
        for (i, rule) in Rule::ALL.iter().enumerate() {
            assert_eq!(*rule as usize, i);
        }
        assert_eq!(Rules::all(), Rules((1 << Rule::COUNT) - 1));
    }

    #[test]
    fn set_operations() {
        let set = Rules::none().with(Rule::MulOne);
        assert!(set.contains(Rule::MulOne));
        assert!(!set.contains(Rule::MulZero));
        assert!(!Rules::all().without(Rule::Factor).contains(Rule::Factor));
        assert!(Rules::exact().contains(Rule::NegOut));
        assert!(!Rules::exact().contains(Rule::DivConst));
    }
}
