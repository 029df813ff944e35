// `move` cannot name a method: the error says so, and the skeleton declares no `move`,
// so the user's impl of the trait, which cannot write one either, gives no E0046.
use bt_runtime::Status;

bt_runtime::bt! {
    leaves Robot { action move  action pick(force: u8) }
    pub tree T { sequence { move pick(3) } }
}

struct Arm;

impl Robot for Arm {
    fn pick(&mut self, _force: u8) -> Status {
        Status::Success
    }
}

fn main() {
    let mut tree = T::new();
    let _ = tree.tick(&mut Arm);
}
