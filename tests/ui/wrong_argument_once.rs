// One wrongly typed argument is one error, at the argument, although an action's
// argument is passed to its tick, its start hook and its halt hook.
#[derive(Debug, Clone, Copy)]
pub enum Grip { Soft }
#[derive(Debug, Clone, Copy)]
pub enum Place { Dock }

bt_runtime::bt! {
    leaves Arm {
        condition holding(grip: Grip)
        action pick(grip: Grip)
        action say(text: String)
    }
    tree Fetch(place: Grip) {
        fallback { holding(place) pick(place) }
    }
    pub tree T {
        sequence { pick(Place::Dock) say("picked") holding(Place::Dock) Fetch(Place::Dock) }
    }
}

fn main() {
    let _ = T::new();
}
