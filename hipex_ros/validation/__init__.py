"""The validation report: hipex_ros against exact results and published reference data."""

from hipex_ros.validation.report import (
    apollo_databook,
    apollo_model,
    build_report,
    Check,
    reference_table,
    ReportSettings,
    run_report,
    ValidationReport,
)

__all__ = ["apollo_databook", "apollo_model", "build_report", "Check", "reference_table",
           "ReportSettings", "run_report", "ValidationReport"]
