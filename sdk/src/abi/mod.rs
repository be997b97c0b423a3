//! The raw plugin ABI: the root module every plugin library exports, the `#[repr(C)]`
//! data it passes, and the adapters between it and the safe traits.
//!
//! Plugin authors never touch this module directly: they implement [`crate::Domain`] or
//! [`crate::Algorithm`] and call [`crate::export_plugin!`]. Hosts use [`PluginLibrary`].
//!
//! The root module is an abi_stable prefix type: functions may be appended after the
//! `last_prefix_field` in later SDK versions (never reordered), and a host checks a
//! library's layout and SDK version before it calls anything in it.

mod export;
mod file_check;
mod import;
mod objects;
mod types;

use abi_stable::{
    library::RootModule,
    package_version_strings,
    sabi_types::VersionStrings,
    std_types::{RResult, RStr, RString},
    StableAbi,
};

pub use export::{root_module_constructor, PluginDefinition, PluginExport};
pub use file_check::check_library_file;
pub use import::PluginLibrary;
pub use objects::{
    FfiAlgorithm, FfiAlgorithmBox, FfiDomain, FfiDomainBox, FfiGenerator, FfiGeneratorMut,
    FfiPlanner, FfiPlannerBox, FfiPlanners, FfiPlannersMut, FfiProblemSet, FfiProblemSetBox,
};
pub use types::{parameters_from_ffi, parameters_to_ffi, ROutcome, RProblem, RRecord, RTensor};

/// The version of this SDK; libraries built against an incompatible one are refused.
pub const SDK_VERSION: &str = env!("CARGO_PKG_VERSION");

/// The name of the symbol under which a plugin library exports its root module header
/// (abi_stable 0.11's root module loader name).
pub const ROOT_MODULE_SYMBOL: &str = "_1as_0lib_1header_0root_bmodule_bloader";

/// The root module of a plugin library.
#[repr(C)]
#[derive(StableAbi)]
#[sabi(kind(Prefix(prefix_ref = PluginModRef)))]
#[sabi(missing_field(panic))]
pub struct PluginMod {
    /// The plugin's [`crate::Manifest`] as JSON.
    pub manifest: extern "C" fn() -> RResult<RString, RString>,

    /// Creates the domain named by a spec string.
    pub create_domain: extern "C" fn(spec: RStr<'_>) -> RResult<FfiDomainBox, RString>,

    /// Creates the algorithm named by a spec string, for a domain given by its
    /// [`crate::DomainInfo`] as JSON, seeded by `seed`.
    #[sabi(last_prefix_field)]
    pub create_algorithm: extern "C" fn(
        spec: RStr<'_>,
        domain_info: RStr<'_>,
        seed: u64,
    ) -> RResult<FfiAlgorithmBox, RString>,
}

impl RootModule for PluginModRef {
    abi_stable::declare_root_module_statics! {PluginModRef}
    const BASE_NAME: &'static str = "opof_plugin";
    const NAME: &'static str = "opof_plugin";
    const VERSION_STRINGS: VersionStrings = package_version_strings!();
}

#[doc(hidden)]
pub mod __private {
    pub use abi_stable::library::{
        __call_root_module_loader, CheckTypeLayout, LibHeader, RootModuleResult,
    };
}

/// Exports a plugin library: the domains and algorithms it provides, under the crate's
/// name and version.
///
/// Call it once at the root of a crate built as `crate-type = ["cdylib", "rlib"]`.
/// Each listed type implements [`crate::DomainFactory`] or [`crate::AlgorithmFactory`];
/// the first domain is the library's default. A panic inside any method becomes an
/// error at the boundary; it never unwinds into the host.
///
/// ```ignore
/// opof_sdk::export_plugin! {
///     domains: [RandomWalk2D, Maze2D],
///     algorithms: [],
/// }
/// ```
#[macro_export]
macro_rules! export_plugin {
    (
        domains: [$($domain:ty),* $(,)?],
        algorithms: [$($algorithm:ty),* $(,)?] $(,)?
    ) => {
        #[doc(hidden)]
        pub struct __OpofPluginExport;

        impl $crate::abi::PluginExport for __OpofPluginExport {
            fn definition() -> &'static $crate::abi::PluginDefinition {
                static DEFINITION: ::std::sync::OnceLock<$crate::abi::PluginDefinition> =
                    ::std::sync::OnceLock::new();
                DEFINITION.get_or_init(|| {
                    $crate::abi::PluginDefinition::new(
                        env!("CARGO_PKG_NAME"),
                        env!("CARGO_PKG_VERSION"),
                    )
                    $(.domain::<$domain>())*
                    $(.algorithm::<$algorithm>())*
                })
            }
        }

        #[doc(hidden)]
        #[export_name = "_1as_0lib_1header_0root_bmodule_bloader"]
        // SAFETY: `LibHeader::from_constructor::<M>` needs a constructor that builds the
        // root module `M` and a header exported under abi_stable's loader symbol, where
        // a host looks for it and checks `M`'s layout before calling anything.
        // `root_module_constructor` builds exactly `PluginModRef`, and the symbol is
        // abi_stable's `ROOT_MODULE_LOADER_NAME` (a unit test of the SDK checks the name).
        pub static __OPOF_PLUGIN_HEADER: $crate::abi::__private::LibHeader = unsafe {
            $crate::abi::__private::LibHeader::from_constructor::<$crate::abi::PluginModRef>(
                $crate::abi::root_module_constructor::<__OpofPluginExport>,
                $crate::abi::__private::CheckTypeLayout::Yes,
            )
        };
    };
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_export_symbol_is_abi_stables_loader_name() {
        assert_eq!(
            super::ROOT_MODULE_SYMBOL,
            abi_stable::library::ROOT_MODULE_LOADER_NAME
        );
    }
}
