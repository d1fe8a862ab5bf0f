//! What the crate docs promise firmware: the controllers, drives and
//! trackers can move into an interrupt handler or be shared behind a mutex
//! (`Send + Sync`), and are plain copyable values.

use sph_core::{AnyScheme, CountTracker, Drive, DsmcIs, Sp, SpF, SpH, SpImpact, SpPid, Tracker};

fn interrupt_safe<T: Send + Sync + Copy + 'static>() {}

#[test]
fn controllers_drives_and_trackers_are_send_sync_copy() {
    interrupt_safe::<SpH<f32, 4, ()>>();
    interrupt_safe::<SpH<f32, 16>>();
    interrupt_safe::<Sp<f32, 4, ()>>();
    interrupt_safe::<SpPid<f32, 4, ()>>();
    interrupt_safe::<SpImpact<f32, 4, ()>>();
    interrupt_safe::<SpF<f32, 4, ()>>();
    interrupt_safe::<DsmcIs<f32, 4, ()>>();
    interrupt_safe::<AnyScheme<f32, 4>>();
    interrupt_safe::<Drive<f32>>();
    interrupt_safe::<Tracker<f32>>();
    interrupt_safe::<CountTracker>();
}
