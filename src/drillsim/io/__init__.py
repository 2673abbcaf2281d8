"""Readers and writers of the drilling industry's data formats."""

from drillsim.io.survey_csv import read_survey_csv
from drillsim.io.witsml import read_witsml_log, read_witsml_trajectory

__all__ = ["read_survey_csv", "read_witsml_log", "read_witsml_trajectory"]
