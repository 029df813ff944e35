//! Testing a generated tree against scripted leaves, without the compiler.
//!
//! Every leaves trait that [`bt!`](crate::bt) generates is also implemented for
//! [`Scripted<S>`] with any `S` that implements [`Script`]: each leaf method, start
//! hook, halt hook and the clock forward to the script, with the leaf's name and
//! arguments. The impl is there in every build, so the crate's integration tests (which
//! see it built without `cfg(test)`) can use it too; it is generic, so it is only
//! compiled for the scripts a test uses, and costs nothing otherwise.
//!
//! With the `std` feature, [`Record`] is a ready-made script: statuses per leaf, a time
//! per tick, and a log of every start, tick, halt and clock read, as text.
//!
//! ```ignore
//! use bt_runtime::testing::{Record, Scripted};
//! let mut leaves = Scripted(Record::new().returns("approach_object", "RS"));
//! let mut tree = PickAndPlace::new();
//! assert_eq!(leaves.tick(&mut tree), (Status::Running, vec![/* ... */]));
//! ```
//!
//! The module itself is `no_std` and needs no allocator: a [`Script`] of your own can
//! record into fixed buffers.

use core::fmt::Debug;
use core::time::Duration;

use crate::Status;

#[cfg(feature = "std")]
mod record;
#[cfg(feature = "std")]
pub use record::Record;

/// Leaves that a [`Script`] drives: the generated leaves trait is implemented for it.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Scripted<S>(pub S);

impl<S> core::ops::Deref for Scripted<S> {
    type Target = S;

    fn deref(&self) -> &S {
        &self.0
    }
}

impl<S> core::ops::DerefMut for Scripted<S> {
    fn deref_mut(&mut self) -> &mut S {
        &mut self.0
    }
}

/// Whether a [`Leaf`] is a condition or an action.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LeafKind {
    /// A condition: its answer is Success (holds) or Failure.
    Condition,
    /// An action.
    Action,
}

/// One call of a leaf method, as [`Scripted`] passes it on.
#[derive(Clone, Copy)]
pub struct Leaf<'a> {
    /// The leaf's name, as declared.
    pub name: &'static str,
    /// Condition or action.
    pub kind: LeafKind,
    /// The arguments, in the order of the parameters; one whose type does not implement
    /// `Debug` shows as `_`.
    pub args: &'a [&'a dyn Debug],
    /// For an action declared with `state Type`: the use's state, as the tree passes it.
    pub state: Option<&'a dyn Debug>,
    /// For a leaf with parameters: every use of it in the trees, as written there with the
    /// arguments of each instance (`at(Place::ShelfA)`), the way `btc run` scripts and
    /// counterexamples name uses; empty otherwise.
    pub uses: &'a [&'a str],
}

impl Debug for Leaf<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Leaf")
            .field("name", &self.name)
            .field("kind", &self.kind)
            .field("args", &self.args)
            .field("state", &self.state)
            .field("uses", &self.uses)
            .finish()
    }
}

impl<'a> Leaf<'a> {
    /// A call of the condition `name`.
    pub const fn condition(name: &'static str, args: &'a [&'a dyn Debug]) -> Self {
        Leaf {
            name,
            kind: LeafKind::Condition,
            args,
            state: None,
            uses: &[],
        }
    }

    /// A call of the action `name`, with the use's state if it has one.
    pub const fn action(
        name: &'static str,
        args: &'a [&'a dyn Debug],
        state: Option<&'a dyn Debug>,
    ) -> Self {
        Leaf {
            name,
            kind: LeafKind::Action,
            args,
            state,
            uses: &[],
        }
    }

    /// The call with the uses of its leaf (see [`Leaf::uses`]).
    pub const fn with_uses(mut self, uses: &'a [&'a str]) -> Self {
        self.uses = uses;
        self
    }

    /// Writes the call as `name` or `name(arg, arg)`, each argument by `Debug`.
    pub fn write_call(&self, out: &mut impl core::fmt::Write) -> core::fmt::Result {
        out.write_str(self.name)?;
        if self.args.is_empty() {
            return Ok(());
        }
        out.write_char('(')?;
        for (i, arg) in self.args.iter().enumerate() {
            if i > 0 {
                out.write_str(", ")?;
            }
            write!(out, "{arg:?}")?;
        }
        out.write_char(')')
    }
}

/// What scripted leaves do: [`Scripted<S>`] calls these for every leaf call of a tree.
pub trait Script {
    /// A condition or action is ticked: what it returns (a condition holds on Success).
    fn tick(&mut self, leaf: Leaf<'_>) -> Status;

    /// The start hook of an action: right before its first tick in a run of one use.
    fn start(&mut self, leaf: Leaf<'_>) {
        let _ = leaf;
    }

    /// The halt hook of an action that was Running.
    fn halt(&mut self, leaf: Leaf<'_>) {
        let _ = leaf;
    }

    /// The clock of the leaves block, read at most once per tick by the timing nodes.
    fn now(&mut self) -> Duration {
        Duration::ZERO
    }
}

impl<S: Script + ?Sized> Script for &mut S {
    fn tick(&mut self, leaf: Leaf<'_>) -> Status {
        (**self).tick(leaf)
    }

    fn start(&mut self, leaf: Leaf<'_>) {
        (**self).start(leaf);
    }

    fn halt(&mut self, leaf: Leaf<'_>) {
        (**self).halt(leaf);
    }

    fn now(&mut self) -> Duration {
        (**self).now()
    }
}

/// An argument on its way to a [`Leaf`]: `(&Arg(&x)).__bt_arg()` is `&x` as `&dyn Debug`
/// when the type implements `Debug`, and a `_` otherwise (the method found first wins).
#[doc(hidden)]
pub struct __BtArg<'a, T>(pub &'a T);

/// See [`__BtArg`]: the method for arguments whose type implements `Debug`.
#[doc(hidden)]
pub trait __BtDebugArg<'a> {
    fn __bt_arg(&self) -> &'a dyn Debug;
}

impl<'a, T: Debug> __BtDebugArg<'a> for __BtArg<'a, T> {
    fn __bt_arg(&self) -> &'a dyn Debug {
        self.0
    }
}

/// See [`__BtArg`]: the method for the other arguments.
#[doc(hidden)]
pub trait __BtOpaqueArg<'a> {
    fn __bt_arg(&self) -> &'a dyn Debug;
}

impl<'a, T> __BtOpaqueArg<'a> for &__BtArg<'a, T> {
    fn __bt_arg(&self) -> &'a dyn Debug {
        &Opaque
    }
}

/// An argument whose type does not implement `Debug`.
struct Opaque;

impl Debug for Opaque {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("_")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct NoDebug;

    #[test]
    // The borrow picks the fallback for types without `Debug`: it is what is tested.
    #[allow(clippy::needless_borrow)]
    fn arguments_show_by_debug_or_as_an_underscore() {
        let (n, place) = (3u8, NoDebug);
        let args = [(&__BtArg(&n)).__bt_arg(), (&__BtArg(&place)).__bt_arg()];
        let leaf = Leaf {
            name: "go",
            kind: LeafKind::Action,
            args: &args,
            state: None,
            uses: &[],
        };
        let mut text = Text::default();
        leaf.write_call(&mut text).unwrap();
        assert_eq!(text.as_str(), "go(3, _)");
    }

    /// A fixed buffer, so that the test needs no allocator.
    #[derive(Default)]
    struct Text {
        bytes: [u8; 32],
        len: usize,
    }

    impl Text {
        fn as_str(&self) -> &str {
            core::str::from_utf8(&self.bytes[..self.len]).unwrap()
        }
    }

    impl core::fmt::Write for Text {
        fn write_str(&mut self, s: &str) -> core::fmt::Result {
            let end = self.len + s.len();
            self.bytes
                .get_mut(self.len..end)
                .ok_or(core::fmt::Error)?
                .copy_from_slice(s.as_bytes());
            self.len = end;
            Ok(())
        }
    }
}
