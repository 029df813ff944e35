pub enum Hand { Left }

bt_runtime::bt! {
    leaves L { action grasp(hand: Hand) }
    tree T { grasp(Hand::Left, 2) }
}

fn main() {}
