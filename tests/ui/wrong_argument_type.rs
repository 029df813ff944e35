#[derive(Debug, Clone, Copy)]
pub enum Hand { Left }

bt_runtime::bt! {
    leaves L { action grasp(hand: Hand) }
    tree T { grasp(42) }
}

fn main() {}
