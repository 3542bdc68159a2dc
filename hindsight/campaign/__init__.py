"""Campaigns: thousands of randomized runs of a mission on Dask, their table, report and summary.

`campaign_file` reads a `*.campaign.yaml` (diagnostics like every reader), `sampling` draws each run's
parameters from the campaign's seed, `missions` checks the scenarios and builds a run's scenario,
`outcome` is the one adapter from a run's trace to the figures a row holds, `worker` runs one task
(each mission compiled and synthesized once per worker process), `table` writes the results as
parquet as they come, `driver` sends the tasks to a Dask cluster, and `report` writes report.html,
summary.json and a replay scenario for each worst run. docs/campaigns.md describes them.
"""
