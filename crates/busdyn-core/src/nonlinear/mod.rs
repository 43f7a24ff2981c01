//! The nonlinear bus model (docs/nonlinear.md): the paper's six links, each carrying a
//! nonlinear characteristic instead of its linear c, b — unilateral tyre contact (lift-off),
//! asymmetric or tabulated dampers with blow-off, tabulated springs with bump and rebound stops,
//! driver–cushion separation. Solved by rk4 and dopri5; its neutral settings are the linear model.

mod events;
mod law;
mod model;
mod spec;
mod table;

pub use events::{ContactFlags, EventCounter, NonlinearEvents};
pub use law::{DamperLaw, LinkLaw, SpringLaw, Stop};
pub use model::{
    LinkSample, NL, NonlinearModel, compressions, linear_laws, link, static_link_forces,
};
pub use spec::{
    DamperTable, NONLINEAR_GROUPS, Nonlinear, NonlinearParamInfo, SUSPENSION_KEYS, SUSPENSIONS,
    SpringTable, SuspensionNonlinear, nonlinear_param_info, nonlinear_param_names,
};
pub use table::Table;
