"""Scenario tests: each builds, on purpose, a situation a rule of the code exists for, and
shows the rule matters: the outcome is wrong with the rule switched off and right with it
on. A code comment that justifies a rule names its scenario here, never an episode seed."""
