-- Tokens that can expire and say when they were last used, and the answers
-- of POST /api/v1/signs kept by Idempotency-Key so that a retried write
-- (its 201 lost at a crash or a timeout) returns the first answer instead
-- of a duplicate. Applied inside one transaction; user_version becomes 5.
ALTER TABLE tokens ADD COLUMN expires TEXT;   -- ISO 8601 UTC, NULL: never
ALTER TABLE tokens ADD COLUMN last_used TEXT; -- ISO 8601 UTC, NULL: never used

CREATE TABLE idempotency (
    key      TEXT PRIMARY KEY,          -- as the client sent it
    body_sha BLOB NOT NULL,             -- SHA-256 of the request body
    sign_id  INTEGER NOT NULL,          -- what the first request created
    created  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
);
