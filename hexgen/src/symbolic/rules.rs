//! The simplification rules, a set of them to switch on, and their hit counts.

use std::fmt;

/// A rewrite applied as a node is built. Constant folding is not a rule: it
/// is how constants are represented (two constants never make a node unless
/// their value is not finite).
///
/// Every rule assumes what the models guarantee at a valid state: no
/// operand is infinite or NaN and no divisor is zero. Where that fails the
/// rewritten graph may answer a number where `f64` answers NaN (`x·0`,
/// `x − x`, `x/x`, `0/x`); the checks of [`crate::model::Checks`] catch
/// those states before any output is used. Rules for which
/// [`Rule::keeps_rounding`] is false also change the last bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rule {
    /// `x·0 → 0`.
    MulZero,
    /// `x·1 → x`.
    MulOne,
    /// `x·(−1) → −x`.
    MulMinusOne,
    /// `x + 0 → x`, `x − 0 → x`, `0 − x → −x`.
    AddZero,
    /// `−(−x) → x`.
    NegNeg,
    /// `x − x → 0`.
    SubSelf,
    /// `x/1 → x`, `x/(−1) → −x`.
    DivOne,
    /// `x/x → 1`.
    DivSelf,
    /// `0/x → 0`.
    ZeroDiv,
    /// `x/c → (1/c)·x`: a multiplication instead of a division.
    DivConst,
    /// `c1·(c2·x) → (c1c2)·x`, `c1·(c2/x) → (c1c2)/x`, and the same for
    /// sums: `c1 ± (c2 ± x)` with the constants added.
    ConstAssoc,
    /// `(c·x)·y → c·(x·y)`, `(c·x)/y → c·(x/y)`, `x/(c·y) → (1/c)·(x/y)`:
    /// constants move out of products, where they meet and fold.
    ConstOut,
    /// `(−x)·(−y) → x·y`, `(−x)/(−y) → x/y`.
    NegProduct,
    /// `(−x)·y → −(x·y)`, `(−x)/y`, `x/(−y) → −(x/y)`: negations move out,
    /// where sums absorb them.
    NegOut,
    /// `c·(−x) → (−c)·x`, `−(c·x) → (−c)·x`, `c/(−x)`, `−(c/x) → (−c)/x`.
    NegConst,
    /// `x + (−y) → x − y`.
    AddNeg,
    /// `x − (−y) → x + y`.
    SubNeg,
    /// `−(x − y) → y − x`.
    NegSub,
    /// `x − c → (−c) + x`: one form for a constant offset.
    SubConst,
    /// Like terms: `c·x ± d·x → (c ± d)·x`, with `x` as `1·x` (so `x + x →
    /// 2·x`, `c·x − x → (c − 1)·x`).
    Collect,
    /// `c·x ± c·y → c·(x ± y)`, `c·x ± (−c)·y → c·(x ∓ y)`.
    Factor,
    /// `√(x·x) → |x|`.
    SqrtSquare,
    /// `√x·√x → x`.
    SquareSqrt,
    /// `|−x| → |x|`, `||x|| → |x|`, `|√x| → √x`, `|x·x| → x·x`.
    AbsRedundant,
    /// `min(x, x) → x`, `max(x, x) → x`.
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
pub struct RuleHits([u64; Rule::COUNT]);

impl RuleHits {
    pub(crate) fn new() -> Self {
        RuleHits([0; Rule::COUNT])
    }

    pub(crate) fn count(&mut self, rule: Rule) {
        self.0[rule as usize] += 1;
    }

    pub fn get(&self, rule: Rule) -> u64 {
        self.0[rule as usize]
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
