//! The errors of the web API: each is an HTTP status with a one-line message, sent as
//! `{"error": "…"}` — also the answers that axum and hyper would otherwise give by
//! themselves (405, 413, 414, 431, a malformed request): see [`crate::head`].

use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};

/// A failed API request.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ApiError {
    /// 400: a parameter that the command line would reject too (the same validation), or
    /// a request parameter that is not understood.
    #[error("{0}")]
    BadRequest(String),
    /// 413: a request beyond a limit of the server (grid size, simulation length, body);
    /// the message names the limit.
    #[error("{0}")]
    TooLarge(String),
    /// 422: valid parameters at which the analysis cannot be done (e.g. the PD skater's
    /// singular implicit equation, a failed integration).
    #[error("{0}")]
    Unprocessable(String),
    /// 503: every worker is busy and the queue of heavy requests is full.
    #[error("{0}")]
    Busy(String),
    /// 404: no such endpoint.
    #[error("{0}")]
    NotFound(String),
    /// 500: a bug (a worker panicked).
    #[error("{0}")]
    Internal(String),
    /// Any other status (405, 414, 431, a `Host` refused, too many connections) with its
    /// message.
    #[error("{1}")]
    Status(StatusCode, String),
}

impl ApiError {
    /// The HTTP status of this error.
    pub fn status(&self) -> StatusCode {
        match self {
            ApiError::BadRequest(_) => StatusCode::BAD_REQUEST,
            ApiError::TooLarge(_) => StatusCode::PAYLOAD_TOO_LARGE,
            ApiError::Unprocessable(_) => StatusCode::UNPROCESSABLE_ENTITY,
            ApiError::Busy(_) => StatusCode::SERVICE_UNAVAILABLE,
            ApiError::NotFound(_) => StatusCode::NOT_FOUND,
            ApiError::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
            ApiError::Status(s, _) => *s,
        }
    }

    /// The body: `{"error": "one line"}`, whatever the cause chain looked like.
    pub fn body(&self) -> String {
        let msg: String = self
            .to_string()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        serde_json::json!({ "error": msg }).to_string()
    }

    fn retry_after(&self) -> bool {
        matches!(self, ApiError::Busy(_))
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let mut r = (
            self.status(),
            [(header::CONTENT_TYPE, "application/json")],
            self.body(),
        )
            .into_response();
        if self.retry_after() {
            r.headers_mut()
                .insert(header::RETRY_AFTER, header::HeaderValue::from_static("1"));
        }
        r
    }
}
