//! The importer's logger, with the categories of the model description switched on and off by
//! fmi2SetDebugLogging.

use super::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};
use std::ffi::CString;

/// Where an instance's messages go.
#[derive(Clone)]
pub struct Logger {
    callback: Option<fmi2CallbackLogger>,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    categories: &'static [&'static str],
    enabled: Vec<bool>,
}

/// fmi2SetDebugLogging named a category the model description does not declare.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown log category \"{name}\"; the categories are {}", known.join(", "))]
pub struct UnknownCategory {
    pub name: String,
    pub known: &'static [&'static str],
}

/// The category a message of this status is filed under (names from the FMI 2.0 standard,
/// section 2.2.4).
pub fn category_of(status: fmi2Status) -> &'static str {
    match status {
        fmi2Status::fmi2OK | fmi2Status::fmi2Pending => "logEvents",
        fmi2Status::fmi2Warning => "logStatusWarning",
        fmi2Status::fmi2Discard => "logStatusDiscard",
        fmi2Status::fmi2Error => "logStatusError",
        fmi2Status::fmi2Fatal => "logStatusFatal",
    }
}

fn c_string(text: &str) -> CString {
    // An interior NUL would end the message early; show it instead.
    CString::new(text.replace('\0', "\\0")).expect("NULs were replaced")
}

impl Logger {
    /// With `logging_on` every category is on; without it only the status categories (a host
    /// that turned debug logging off still learns why a call failed).
    pub fn new(
        callback: Option<fmi2CallbackLogger>,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        categories: &'static [&'static str],
        logging_on: bool,
    ) -> Logger {
        let enabled = categories
            .iter()
            .map(|c| logging_on || (c.starts_with("logStatus")))
            .collect();
        Logger {
            callback,
            environment,
            instance_name: c_string(instance_name),
            categories,
            enabled,
        }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("")
    }

    fn is_enabled(&self, category: &str) -> bool {
        let on = |name: &str| {
            self.categories
                .iter()
                .position(|c| *c == name)
                .map(|i| self.enabled[i])
        };
        match on(category) {
            Some(true) => true,
            Some(false) => on("logAll").unwrap_or(false),
            // A category the model description does not declare cannot be switched off.
            None => true,
        }
    }

    /// fmi2SetDebugLogging: no category names switch all of them; unknown names are rejected
    /// before anything changes.
    pub fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Result<(), UnknownCategory> {
        if let Some(bad) = names.iter().find(|n| !self.categories.contains(n)) {
            return Err(UnknownCategory {
                name: (*bad).to_owned(),
                known: self.categories,
            });
        }
        if names.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
        } else {
            for name in names {
                let i = self
                    .categories
                    .iter()
                    .position(|c| c == name)
                    .expect("checked above");
                self.enabled[i] = on;
            }
        }
        Ok(())
    }

    /// Sends a message under the category of its status.
    pub fn log(&self, status: fmi2Status, message: &str) {
        self.log_category(status, category_of(status), message)
    }

    pub fn log_category(&self, status: fmi2Status, category: &str, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        if !self.is_enabled(category) {
            return;
        }
        let category = c_string(category);
        let message = c_string(message);
        // SAFETY: the callback was given by the importer in fmi2Instantiate and stays valid for
        // the life of the instance (FMI 2.0, 2.1.5); every pointer passed is a live C string;
        // the message goes in as the argument of "%s", never as the format.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}
