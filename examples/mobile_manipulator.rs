//! A mobile manipulator that fetches an object while it watches its battery, in
//! `trees/mobile_manipulator.bt`, which imports `trees/parts/navigation.bt` (compiled
//! with `bt_file!`). One tick is one second of the robot's clock.
//!
//! Every drive is a use of `GoTo(place)`: its `navigate_to` keeps the drive's
//! navigation goal as per-use state, sent by the start hook and cancelled by the halt
//! hook. The aisle to shelf B is crowded the first time: that drive runs out of its 8 s
//! (`timeout`), its goal is cancelled, the robot waits 2 s (`delay`) and sends a new
//! goal. On the way home a person steps into the path: the drive is halted, and resumes
//! with a new goal after the wait. The robot searches two shelves (memory fallback),
//! retries a slipping grasp, and, when the battery runs low, the parallel's monitor
//! fails: the task is halted and the robot goes to its dock and charges; then the
//! mission starts again, and the robot, still holding the object, brings it home.

use std::time::Duration;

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

/// The navigation goal of one use of `navigate_to`: what a navigation stack would be
/// sent, and how far the robot still has to drive.
#[derive(Debug, Clone, Default)]
pub struct Goal {
    /// The goal's number, as the navigation stack acknowledged it; 0 before the start.
    id: u32,
    /// Seconds of driving left.
    remaining: u32,
}

bt_runtime::bt_file!("trees/mobile_manipulator.bt");

struct World {
    /// The robot's clock: one second a tick.
    time: Duration,
    /// Where the robot is; `None` between places.
    at: Option<Place>,
    battery: u32,
    holding: bool,
    delivered: bool,
    pick_attempts: u32,
    /// Goals sent so far.
    goals: u32,
    /// Whether the aisle to shelf B is still crowded (the first drive there).
    crowded: bool,
    /// Ticks into the scan, the pick, the docking or the charge in progress.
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

    /// How long a drive to `place` takes, in seconds.
    fn drive_time(&mut self, place: Place) -> u32 {
        match place {
            Place::ShelfB if self.crowded => {
                self.crowded = false;
                12
            }
            Place::ShelfB | Place::Home => 4,
            Place::ShelfA | Place::Dock => 3,
        }
    }
}

impl Robot for World {
    fn battery_ok(&mut self) -> bool {
        let holds = self.battery > 20;
        self.trace.checked("battery_ok", holds)
    }

    fn at(&mut self, place: Place) -> bool {
        let holds = self.at == Some(place);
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

    fn start_navigate_to(&mut self, goal: &mut Goal, place: Place) {
        self.goals += 1;
        goal.id = self.goals;
        goal.remaining = self.drive_time(place);
        self.at = None;
        self.trace.started(
            &format!("navigate_to({place:?})"),
            &format!("goal #{} sent", goal.id),
        );
    }

    fn navigate_to(&mut self, goal: &mut Goal, place: Place) -> Status {
        self.battery = self.battery.saturating_sub(1);
        goal.remaining = goal.remaining.saturating_sub(1);
        let status = if goal.remaining == 0 {
            self.at = Some(place);
            Status::Success
        } else {
            Status::Running
        };
        self.trace
            .ticked(&format!("navigate_to({place:?})"), status)
    }

    fn halt_navigate_to(&mut self, goal: &mut Goal, place: Place) {
        self.trace.halted(&format!(
            "navigate_to({place:?}) (goal #{} cancelled)",
            goal.id
        ));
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

    fn now(&mut self) -> Duration {
        self.time
    }
}

fn main() {
    let mut world = World {
        time: Duration::ZERO,
        at: Some(Place::Home),
        battery: 38,
        holding: false,
        delivered: false,
        pick_attempts: 0,
        goals: 0,
        crowded: true,
        busy: 0,
        path_blocked: false,
        trace: Trace::default(),
    };
    let mut mission = Mission::new();
    for tick in 1..=120 {
        world.time = Duration::from_secs(tick - 1);
        world.path_blocked = (BLOCKED..BLOCKED + 2).contains(&tick);
        if tick == BLOCKED {
            world.trace.note("a person steps into the robot's path");
        }
        let status = mission.tick(&mut world);
        world.trace.finish(tick as u32, status);
        let at = world
            .at
            .map_or("on the way".to_owned(), |p| format!("at {p:?}"));
        println!(
            "         {:>3} s, battery {}%, {at}, holding: {}",
            world.time.as_secs(),
            world.battery,
            world.holding
        );
        if status == Status::Running {
            continue;
        }
        if world.delivered {
            println!(
                "\nthe object is home after {tick} ticks; battery {}%; {} navigation goals sent",
                world.battery, world.goals
            );
            return;
        }
        // The mission recharged instead: the next tick starts it afresh.
        world.trace.note("recharged: the mission starts again");
    }
}

/// The tick at which a person steps into the path, for two ticks.
const BLOCKED: u64 = 25;
