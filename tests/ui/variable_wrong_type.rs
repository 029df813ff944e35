// A variable passed to a port of another type: rustc's error lands on the argument.
#[derive(Debug, Clone, Default)]
struct Goal;
#[derive(Debug, Clone, Default)]
struct Path;
// Both variables have values: the proof of definite writes has nothing to say, and
// rustc's type error is the one reported.

bt_runtime::bt! {
    leaves Robot {
        action plan(goal: in Goal, path: out Path)
    }
    tree Go {
        var goal: Goal = Goal
        var path: Path = Path
        plan(path, goal)
    }
}

fn main() {}
