//! The errors of the web API: each is an HTTP status with a one-line message, sent as
//! `{"error": "…"}`.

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
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        // one line, whatever the cause chain looked like
        let msg: String = self
            .to_string()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        let body = serde_json::json!({ "error": msg }).to_string();
        let mut r = (
            self.status(),
            [(header::CONTENT_TYPE, "application/json")],
            body,
        )
            .into_response();
        if matches!(self, ApiError::Busy(_)) {
            r.headers_mut()
                .insert(header::RETRY_AFTER, header::HeaderValue::from_static("1"));
        }
        r
    }
}
