// A variable whose type has no `Default` and no value: one error, at the type, however
// many instances of its tree are made.
#[derive(Debug, Clone)]
struct Goal;

bt_runtime::bt! {
    leaves Robot {
        action plan(goal: out Goal)
        action drive(goal: in Goal)
    }
    tree Go {
        var goal: Goal
        sequence { plan(goal) drive(goal) }
    }
    tree Patrol { sequence { Go Go } }
}

fn main() {}
