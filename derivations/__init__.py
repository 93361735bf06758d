"""The CLI, the claims ledger, the report and its figures: theory and numerics composed."""
