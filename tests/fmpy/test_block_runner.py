"""The package's FMI 3.0 block runner (`pittedgear.runner.BlockRunner`) on the FMI 3.0 archive
($PGP_FMU3, default target/fmu/PittedGearPair-fmi3.fmu): its records equal the FMI 2.0 runner's
on the FMI 2.0 archive bit for bit (with and without transient, block lengths that do and do not
divide the record, another sample rate, several outputs, the instance reused), and what the FMU
refuses reaches the caller as the package's CaseError with the FMU's own message."""

from __future__ import annotations

import numpy as np
import pytest
from pittedgear.fmu import extract_fmu
from pittedgear.runner import BlockRunner, CaseError, Record, Runner, runner_for

OUTPUTS = ["sensor.a_y", "mesh.force", "pinion.w"]
RECORDS = [
    Record(51200.0, 0.0, 0.05),  # sample 0 is the initial output, which no block holds
    Record(51200.0, 0.03, 0.05),
    Record(25600.0, 0.0131, 0.0371),  # another rate; neither length below divides the record
]


@pytest.fixture(scope="module")
def unzip3(fmu3_file, tmp_path_factory) -> str:
    return extract_fmu(fmu3_file, tmp_path_factory.mktemp("fmu3"))


@pytest.fixture(scope="module")
def per_sample(unzipdir, md):
    with Runner(unzipdir, md, instance_name="per-sample") as runner:
        yield runner


@pytest.mark.parametrize("length", [1, 333, 4096])
def test_block_records_equal_the_per_sample_runner_bit_for_bit(unzip3, per_sample, length):
    values = {"pitting.level": 3, "pinion.w_start": 170.0}
    with BlockRunner(unzip3, instance_name="blocks", block_length=length) as blocks:
        for record in RECORDS:
            want, _ = per_sample.run(values, record, OUTPUTS)
            for _ in range(2):  # a fresh instance, then the same one reset
                got, seconds = blocks.run(values, record, OUTPUTS)
                assert seconds > 0
                for name in OUTPUTS:
                    assert got[name].shape == (record.samples,) and got[name].flags.c_contiguous
                    assert np.array_equal(got[name].view(np.uint64), want[name].view(np.uint64)), (record, name)
        assert blocks.runs == 2 * len(RECORDS)


def test_runner_for_picks_the_runner_by_fmi_version(unzip3, unzipdir):
    with runner_for(unzip3) as r3, runner_for(unzipdir) as r2:
        assert isinstance(r3, BlockRunner) and type(r2) is Runner
        assert r3.block_outputs == ["sensor.a_y", "mesh.force", "mesh.stiffness", "mesh.dte", "pinion.w"]


REFUSED = [
    # (start values, outputs, part of the error)
    ({"pitting.levle": 3}, ["sensor.a_y"], "the FMU has no variable 'pitting.levle'"),
    ({}, ["sensor.a_z"], "the FMU has no variable 'sensor.a_z'"),
    ({}, ["gear.w"], "no block array for 'gear.w'"),
    # refused at the fmi3SetInt32, naming the variable and its bound
    ({"pitting.level": 9}, ["sensor.a_y"], "value 9 for `pitting.level` (vr 38) is above its max 3"),
    # accepted when set, refused at initialization
    ({"pitting.custom": "1.9, 10, 0.3, 0.2, 9"}, ["sensor.a_y"], "not below the tooth half-thickness"),
    # accepted at initialization, refused by the first step
    ({"pinion.tau": 1e9, "gear.tau": -1e9 * 47 / 18}, ["sensor.a_y"], "needs more integrator steps than its budget"),
]


@pytest.mark.parametrize("values,outputs,message", REFUSED, ids=[r[2][:30] for r in REFUSED])
def test_what_the_fmu_refuses_raises_case_error_with_its_message(unzip3, values, outputs, message):
    with BlockRunner(unzip3, instance_name="refused") as blocks:
        with pytest.raises(CaseError) as e:
            blocks.run(values, Record(51200.0, 0.0, 0.05), outputs)
        assert message in str(e.value)
        # the same instance runs the next case after the refusal
        good, _ = blocks.run({}, Record(51200.0, 0.0, 0.01), ["sensor.a_y"])
        assert np.isfinite(good["sensor.a_y"]).all()
