//! A mobile manipulator that fetches an object while it watches its battery, in
//! `trees/mobile_manipulator.bt` (compiled with `bt_file!`). It searches two shelves
//! (memory fallback), retries a slipping grasp, waits while its path is blocked, and,
//! when the battery runs low on the way home, the parallel's monitor fails: the task is
//! halted and the robot goes to its dock and charges; then the mission starts again,
//! and the robot, still holding the object, brings it home.

use bt_examples::Trace;
use bt_runtime::Status;

/// Where the robot can be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    Home,
    ShelfA,
    ShelfB,
    Dock,
}

bt_runtime::bt_file!("trees/mobile_manipulator.bt");

struct World {
    at: Place,
    /// Where the robot is driving to, and the ticks still to go.
    driving: Option<(Place, u32)>,
    battery: u32,
    holding: bool,
    delivered: bool,
    pick_attempts: u32,
    /// Ticks into the scan, the pick, the wait, the docking or the charge in progress.
    busy: u32,
    path_blocked: bool,
    trace: Trace,
}

impl World {
    /// One step of a multi-tick action: Running until `ticks` steps are done.
    fn step(&mut self, ticks: u32) -> bool {
        self.busy += 1;
        let done = self.busy >= ticks;
        if done {
            self.busy = 0;
        }
        done
    }
}

impl Robot for World {
    fn battery_ok(&mut self) -> bool {
        let holds = self.battery > 20;
        self.trace.checked("battery_ok", holds)
    }

    fn at(&mut self, place: Place) -> bool {
        let holds = self.at == place;
        self.trace.checked(&format!("at({place:?})"), holds)
    }

    fn path_blocked(&mut self) -> bool {
        let holds = self.path_blocked;
        self.trace.checked("path_blocked", holds)
    }

    fn holding_object(&mut self) -> bool {
        let holds = self.holding;
        self.trace.checked("holding_object", holds)
    }

    fn navigate_to(&mut self, place: Place, speed: f32) -> Status {
        let name = format!("navigate_to({place:?})");
        if self.at == place {
            return self.trace.ticked(&name, Status::Success);
        }
        let remaining = match self.driving {
            Some((target, remaining)) if target == place => remaining,
            _ => (2.4 / speed).ceil() as u32,
        };
        self.battery = self.battery.saturating_sub(3);
        let status = if remaining <= 1 {
            self.at = place;
            self.driving = None;
            Status::Success
        } else {
            self.driving = Some((place, remaining - 1));
            Status::Running
        };
        self.trace.ticked(&name, status)
    }

    fn halt_navigate_to(&mut self, place: Place, _speed: f32) {
        self.driving = None;
        self.trace.halted(&format!("navigate_to({place:?})"));
    }

    fn scan_shelf(&mut self, shelf: u32) -> Status {
        let status = match self.step(2) {
            false => Status::Running,
            true if shelf == 2 => Status::Success,
            true => Status::Failure,
        };
        self.trace.ticked(&format!("scan_shelf({shelf})"), status)
    }

    fn halt_scan_shelf(&mut self, shelf: u32) {
        self.busy = 0;
        self.trace.halted(&format!("scan_shelf({shelf})"));
    }

    fn pick(&mut self, grip_force: u8) -> Status {
        let _ = grip_force;
        let status = if !self.step(2) {
            Status::Running
        } else {
            self.pick_attempts += 1;
            // The first grasp slips; the second holds.
            if self.pick_attempts >= 2 {
                self.holding = true;
                Status::Success
            } else {
                Status::Failure
            }
        };
        self.trace.ticked("pick", status)
    }

    fn halt_pick(&mut self, _grip_force: u8) {
        self.busy = 0;
        self.trace.halted("pick");
    }

    fn drop_object(&mut self) -> Status {
        self.holding = false;
        self.delivered = true;
        self.trace.ticked("drop_object", Status::Success)
    }

    fn wait_ticks(&mut self, count: u16) -> Status {
        let status = if self.step(u32::from(count)) {
            Status::Success
        } else {
            Status::Running
        };
        self.trace.ticked(&format!("wait_ticks({count})"), status)
    }

    fn halt_wait_ticks(&mut self, count: u16) {
        self.busy = 0;
        self.trace.halted(&format!("wait_ticks({count})"));
    }

    fn say(&mut self, text: &'static str) -> Status {
        self.trace.note(format!("robot says: {text}"));
        self.trace.ticked("say", Status::Success)
    }

    fn dock(&mut self) -> Status {
        let status = if self.step(2) {
            Status::Success
        } else {
            Status::Running
        };
        self.trace.ticked("dock", status)
    }

    fn charge(&mut self) -> Status {
        let status = if self.step(2) {
            self.battery += 25;
            Status::Success
        } else {
            Status::Running
        };
        self.trace.ticked("charge", status)
    }
}

fn main() {
    let mut world = World {
        at: Place::Home,
        driving: None,
        battery: 45,
        holding: false,
        delivered: false,
        pick_attempts: 0,
        busy: 0,
        path_blocked: false,
        trace: Trace::default(),
    };
    let mut mission = Mission::new();
    for tick in 1..=80 {
        world.path_blocked = (13..=14).contains(&tick);
        if tick == 13 {
            world.trace.note("a person steps into the robot's path");
        }
        let status = mission.tick(&mut world);
        world.trace.finish(tick, status);
        println!(
            "         battery {}%, at {:?}, holding: {}",
            world.battery, world.at, world.holding
        );
        if status == Status::Running {
            continue;
        }
        if world.delivered {
            println!(
                "\nthe object is home after {tick} ticks; battery {}%",
                world.battery
            );
            return;
        }
        // The mission recharged instead: the next tick starts it afresh.
        world.trace.note("recharged: the mission starts again");
    }
}
