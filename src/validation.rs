//! A small validation API in the style of `geo`'s `Validation` trait: ask
//! whether a value is valid, for its first problem, or for all of them.

use std::ops::ControlFlow;

/// Something that can be checked for problems.
///
/// Implementors provide [`Validation::visit_invalidities`]; the rest follows.
pub trait Validation {
    /// One problem found.
    type Invalidity;

    /// Calls `visit` with each problem in a fixed order, stopping early when
    /// `visit` returns [`ControlFlow::Break`].
    fn visit_invalidities(&self, visit: &mut dyn FnMut(Self::Invalidity) -> ControlFlow<()>);

    /// The first problem, if any.
    fn check(&self) -> Result<(), Self::Invalidity> {
        let mut first = None;
        self.visit_invalidities(&mut |e| {
            first = Some(e);
            ControlFlow::Break(())
        });
        first.map_or(Ok(()), Err)
    }

    /// Every problem, in order.
    fn invalidities(&self) -> Vec<Self::Invalidity> {
        let mut all = Vec::new();
        self.visit_invalidities(&mut |e| {
            all.push(e);
            ControlFlow::Continue(())
        });
        all
    }

    /// True when there is no problem.
    fn is_valid(&self) -> bool {
        self.check().is_ok()
    }
}
