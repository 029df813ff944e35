// A per-use state whose type has no `Default`: one error, at the type, however many
// uses of the action start and halt it.
#[derive(Debug, Clone)]
struct Goal;

bt_runtime::bt! {
    leaves Robot {
        action drive state Goal
        action beep
    }
    tree Patrol { sequence { drive beep drive } }
}

fn main() {}
