// A tree with variables and ports compiles, with `vars` on the trees that are run.
// `Fetch::new` is not a `const fn`: the `GoTo` it uses has a variable without a value.
#[derive(Debug, Clone, Default)]
pub struct Pose(pub i32);

impl Pose {
    pub const AT: Pose = Pose(3);
}

bt_runtime::bt! {
    pub leaves Nav {
        action compute_path(goal: in Pose, path: out Vec<i32>)
        action follow(path: in Vec<i32>)
        action bump(n: inout u32)
    }
    tree GoTo(goal: in Pose) {
        var path: Vec<i32>
        sequence { compute_path(goal, path) follow(path) }
    }
    pub tree Fetch {
        var n: u32 = 1
        sequence { GoTo(Pose::AT) bump(n) }
    }
}

fn main() {
    let _ = Fetch::new().vars.n;
    let _ = GoTo::new().vars.goal;
}
