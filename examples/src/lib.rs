//! Shared pieces of the example simulations: a per-tick trace of what the leaves did.

use bt_runtime::Status;

/// What happened during one tick, printed as one line per tick:
/// `tick  4  object_close → F, approach_object → R, halt pick_object  ⇒ Running`.
#[derive(Debug, Default)]
pub struct Trace {
    events: Vec<String>,
    notes: Vec<String>,
}

impl Trace {
    /// Records that `leaf` was ticked and returned `status`.
    pub fn ticked(&mut self, leaf: &str, status: Status) -> Status {
        self.events.push(format!("{leaf} → {}", status.letter()));
        status
    }

    /// Records a condition's answer.
    pub fn checked(&mut self, leaf: &str, holds: bool) -> bool {
        self.ticked(leaf, Status::from_bool(holds));
        holds
    }

    /// Records that the start hook of `leaf` was called and what it did, as
    /// `start pick_object (gripper: close)`.
    pub fn started(&mut self, leaf: &str, what: &str) {
        self.events.push(format!("start {leaf} ({what})"));
    }

    /// Records that the halt hook of `leaf` was called.
    pub fn halted(&mut self, leaf: &str) {
        self.events.push(format!("halt {leaf}"));
    }

    /// Records something that happened in the world, printed before the tick's line.
    pub fn note(&mut self, note: impl Into<String>) {
        self.notes.push(note.into());
    }

    /// Prints the notes recorded so far.
    pub fn print_notes(&mut self, tick: u32) {
        for note in self.notes.drain(..) {
            println!("tick {tick:>2}  ! {note}");
        }
    }

    /// Prints the notes recorded so far on stderr, when stdout belongs to something else.
    pub fn eprint_notes(&mut self, tick: u32) {
        for note in self.notes.drain(..) {
            eprintln!("tick {tick:>2}  ! {note}");
        }
    }

    /// Forgets the leaves recorded so far (when something else shows the tick).
    pub fn clear(&mut self) {
        self.events.clear();
    }

    /// Prints the tick's line and clears the trace for the next one.
    pub fn finish(&mut self, tick: u32, status: Status) {
        self.print_notes(tick);
        println!(
            "tick {tick:>2}  {:<108} ⇒ {status:?}",
            self.events.join(", ")
        );
        self.events.clear();
    }
}
