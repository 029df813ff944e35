// A tree with variables and ports compiles with scripted leaves, and a tree whose
// variables all have values keeps a `const fn new`.
#[derive(Debug, Clone, Default)]
pub struct Pose(pub i32);

impl Pose {
    pub const AT: Pose = Pose(3);
}

bt_runtime::bt! {
    pub leaves Nav {
        action compute_path(goal: in Pose, path: out Vec<i32>)
        action bump(n: inout u32)
    }
    tree GoTo(goal: in Pose) {
        var path: Vec<i32>
        compute_path(goal, path)
    }
    pub tree Fetch {
        var n: u32 = 1
        sequence { GoTo(Pose::AT) bump(n) }
    }
}

const FETCH: Fetch = Fetch::new();

fn main() {
    let _ = FETCH.vars.n;
    let _ = GoTo::new().vars.goal;
}
