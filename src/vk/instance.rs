//! The Vulkan instance, the validation layer and the debug-utils messenger.

use crate::error::{Error, Result, VkResultExt};
use ash::vk;
use std::ffi::{c_void, CStr};
use std::sync::{Arc, Mutex};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// What the validation layer said at warning or error severity, in order.
#[derive(Clone, Default, Debug)]
pub struct ValidationLog(Arc<Mutex<Vec<String>>>);

impl ValidationLog {
    pub fn messages(&self) -> Vec<String> {
        self.0.lock().map(|m| m.clone()).unwrap_or_default()
    }
    /// The messages so far, leaving the log empty (for a check that expects some).
    pub fn take(&self) -> Vec<String> {
        self.0.lock().map(|mut m| std::mem::take(&mut *m)).unwrap_or_default()
    }
    fn push(&self, message: String) {
        if let Ok(mut m) = self.0.lock() {
            m.push(message);
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct InstanceOptions {
    /// Enable the Khronos validation layer and route its messages into [`ValidationLog`].
    pub validation: bool,
    /// Also enable synchronisation validation (implies `validation`).
    pub sync_validation: bool,
    /// Print validation messages to stderr as they arrive.
    pub print_messages: bool,
    /// The display a window will present on (the viewer): enables the surface extensions it
    /// needs ([`super::Surface`]).
    pub presentation: Option<raw_window_handle::RawDisplayHandle>,
}

pub struct Instance {
    // Field order is not drop order here: `Drop` below destroys explicitly.
    /// Keeps the Vulkan loader loaded for as long as the instance lives (and loads the surface
    /// functions).
    pub(crate) entry: ash::Entry,
    pub(crate) raw: ash::Instance,
    pub(crate) debug_utils: Option<ash::ext::debug_utils::Instance>,
    messenger: vk::DebugUtilsMessengerEXT,
    log: ValidationLog,
    // Owned by the messenger's callback as its user data; freed after the messenger.
    sink: *mut Sink,
}

struct Sink {
    log: ValidationLog,
    print: bool,
}

// SAFETY: `sink` is only dereferenced by the validation callback, which the layer may call from
// any thread; `Sink` holds a Mutex-protected log and a bool.
unsafe impl Send for Instance {}
unsafe impl Sync for Instance {}

impl Instance {
    pub fn new(options: &InstanceOptions) -> Result<Arc<Instance>> {
        // SAFETY: loading the system's Vulkan loader; it stays loaded as long as `entry` lives.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| Error::NoLoader(e.to_string()))?;
        let validation = options.validation || options.sync_validation;

        // SAFETY: plain queries of the loader.
        let layers = unsafe { entry.enumerate_instance_layer_properties() }.call("vkEnumerateInstanceLayerProperties")?;
        let has_layer = layers.iter().any(|l| l.layer_name_as_c_str().ok() == Some(VALIDATION_LAYER));
        if validation && !has_layer {
            return Err(Error::NoValidationLayer);
        }
        // SAFETY: as above.
        let extensions = unsafe { entry.enumerate_instance_extension_properties(None) }
            .call("vkEnumerateInstanceExtensionProperties")?;
        let has_debug_utils = validation
            || extensions.iter().any(|e| e.extension_name_as_c_str().ok() == Some(ash::ext::debug_utils::NAME));

        let app = vk::ApplicationInfo::default()
            .application_name(c"sepao")
            .application_version(1)
            .engine_name(c"sepao")
            .api_version(vk::API_VERSION_1_3);
        let layer_names = if validation { vec![VALIDATION_LAYER.as_ptr()] } else { vec![] };
        let mut extension_names = if has_debug_utils { vec![ash::ext::debug_utils::NAME.as_ptr()] } else { vec![] };
        if let Some(display) = options.presentation {
            let surface = ash_window::enumerate_required_extensions(display).map_err(|result| Error::Presentation(format!(
                "this Vulkan loader cannot present to the display ({result:?}): no surface extension for it"
            )))?;
            let missing: Vec<String> = surface
                .iter()
                // SAFETY: ash-window returns pointers to static NUL-terminated names.
                .map(|&name| unsafe { CStr::from_ptr(name) })
                .filter(|name| !extensions.iter().any(|e| e.extension_name_as_c_str().ok() == Some(*name)))
                .map(|name| name.to_string_lossy().into_owned())
                .collect();
            if !missing.is_empty() {
                return Err(Error::Presentation(format!("the Vulkan loader lacks the surface extension(s) {} that presenting to this display needs", missing.join(", "))));
            }
            extension_names.extend_from_slice(surface);
        }

        let log = ValidationLog::default();
        let sink = Box::into_raw(Box::new(Sink { log: log.clone(), print: options.print_messages }));
        let mut messenger_info = vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR)
            .message_type(
                vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                    | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                    | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
            )
            .pfn_user_callback(Some(debug_callback))
            .user_data(sink.cast());
        let enabled_features = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut validation_features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled_features);

        let mut create_info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_layer_names(&layer_names)
            .enabled_extension_names(&extension_names);
        if validation {
            // Chained at creation, so instance creation and destruction are validated too.
            create_info = create_info.push_next(&mut messenger_info);
            if options.sync_validation {
                create_info = create_info.push_next(&mut validation_features);
            }
        }
        // SAFETY: every pointer in create_info refers to locals alive across the call.
        let raw = match unsafe { entry.create_instance(&create_info, None) } {
            Ok(raw) => raw,
            Err(result) => {
                // SAFETY: the sink was never handed to a live messenger.
                drop(unsafe { Box::from_raw(sink) });
                // The loader answers INCOMPATIBLE_DRIVER when it finds no driver at all.
                return Err(match result {
                    vk::Result::ERROR_INCOMPATIBLE_DRIVER => Error::NoDevice,
                    result => Error::Vulkan { call: "vkCreateInstance", result },
                });
            }
        };
        let debug_utils = has_debug_utils.then(|| ash::ext::debug_utils::Instance::new(&entry, &raw));
        let mut instance = Instance { entry, raw, debug_utils, messenger: vk::DebugUtilsMessengerEXT::null(), log, sink };
        if validation {
            if let Some(du) = &instance.debug_utils {
                // SAFETY: messenger_info's user data (the sink) lives until Instance::drop.
                instance.messenger = unsafe { du.create_debug_utils_messenger(&messenger_info, None) }
                    .call("vkCreateDebugUtilsMessengerEXT")?;
            }
        }
        Ok(Arc::new(instance))
    }

    /// The validation layer's warnings and errors so far (empty without validation).
    pub fn validation_log(&self) -> ValidationLog {
        self.log.clone()
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: every Device holds an Arc<Instance>, so all devices are gone by now.
        unsafe {
            if let Some(du) = &self.debug_utils {
                if self.messenger != vk::DebugUtilsMessengerEXT::null() {
                    du.destroy_debug_utils_messenger(self.messenger, None);
                }
            }
            self.raw.destroy_instance(None);
            drop(Box::from_raw(self.sink));
        }
    }
}

unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data; `user` is the Sink set at creation.
    let (message, sink) = unsafe {
        let message = if data.is_null() || (*data).p_message.is_null() {
            String::from("(no message)")
        } else {
            CStr::from_ptr((*data).p_message).to_string_lossy().into_owned()
        };
        (message, &*(user as *const Sink))
    };
    let line = format!("[{severity:?} {kind:?}] {message}");
    if sink.print {
        eprintln!("vulkan: {line}");
    }
    sink.log.push(line);
    vk::FALSE
}
