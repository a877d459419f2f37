"""primgrasp.Detector on numpy arrays and files: the same detection, and the same JSON text, as
`primgrasp detect`."""
import json
import re

import numpy as np
import pytest

import primgrasp
from conftest import run_cli, without_timing


def timing_blanked(text):
    return re.sub(r'"timing_ms": \{[^}]*\}', '"timing_ms": {}', text)


def test_mug_via_numpy_equals_the_cli_json(mug_pcd, work_dir):
    out = work_dir / "mug.cli.json"
    run_cli("detect", mug_pcd, "--output", out)
    cli = json.loads(out.read_text())
    points, colors = primgrasp.read_cloud(mug_pcd)
    assert points.shape == (480, 640, 3) and points.dtype == np.float32
    assert colors.shape == (480, 640) and colors.dtype == np.uint32
    detection = primgrasp.Detector().detect(points, colors, source=str(mug_pcd))
    assert without_timing(json.loads(detection.to_json())) == without_timing(cli)
    assert len(cli["objects"]) >= 1  # the mug
    # The text itself, not only its content: the same writer and layout.
    assert timing_blanked(detection.to_json()) == timing_blanked(out.read_text())


def test_detect_file_and_indices_equal_the_cli(scene_pcd, scene_cli_json):
    detection = primgrasp.Detector().detect_file(scene_pcd)
    assert without_timing(json.loads(detection.to_json(indices=True))) == without_timing(
        scene_cli_json)
    assert "indices" not in json.loads(detection.to_json())["objects"][0]


def test_the_objects_carry_what_the_json_says(scene_pcd, scene_cli_json):
    detection = primgrasp.Detector().detect_file(scene_pcd)
    doc = scene_cli_json
    assert detection.input.width == 320 and detection.input.height == 240
    assert detection.input.organized and detection.input.path == str(scene_pcd)
    assert detection.frame_source == doc["frame"]["source"]
    np.testing.assert_array_equal(detection.camera_to_base, doc["frame"]["camera_to_base"])
    plane = detection.support_plane
    np.testing.assert_array_equal(plane.normal, doc["support_plane"]["normal"])
    assert plane.offset == doc["support_plane"]["offset"]
    assert len(plane.inliers) == doc["support_plane"]["inliers"]
    assert [o.primitive.type for o in detection.objects] == ["cylinder", "sphere"]
    for obj, ref in zip(detection.objects, doc["objects"]):
        assert obj.id == ref["id"] and obj.num_points == ref["num_points"]
        assert obj.delta == ref["delta"] and obj.band == ref["band"]
        np.testing.assert_array_equal(obj.centroid, ref["centroid"])
        np.testing.assert_array_equal(obj.indices, ref["indices"])
        np.testing.assert_array_equal(obj.grasp_order, ref["grasp_order"])
        assert [(m.label, m.reason, m.message) for m in obj.missing_grasps] == \
            [(m["label"], m["reason"], m["message"]) for m in ref["missing_grasps"]]
        assert obj.primitive.rmse == ref["primitive"]["rmse"]
        assert obj.primitive.num_inliers == ref["primitive"]["num_inliers"]
        types = obj.primitive.param_types
        assert types == {k: v["type"] for k, v in ref["primitive"]["parameters"].items()}
        assert {k: list(v) for k, v in obj.primitive.params.items() if types[k] != "indices"} == \
            ref["primitive"]["params"]
        assert len(obj.grasps) == len(ref["grasps"]) > 0
        for grasp, g in zip(obj.grasps, ref["grasps"]):
            assert (grasp.kind, grasp.label) == (g["kind"], g["label"])
            for name in ("g_p", "g_p_offset", "g1", "g2", "pose", "pre_grasp"):
                np.testing.assert_array_equal(getattr(grasp, name), g[name], err_msg=name)
            assert grasp.pose.shape == (4, 4) and grasp.g1.shape == (3,)
            assert grasp.fits_gripper == g["fits_gripper"] and grasp.score == g["score"]
            assert grasp.strategy == g["strategy"]  # the plugin that made it (schema 1.4)
            assert grasp.collision == g["collision"]


def test_arrays_are_read_only_views_that_outlive_the_detection(scene_pcd):
    detection = primgrasp.Detector().detect_file(scene_pcd)
    pose = detection.objects[0].grasps[0].pose
    indices = detection.objects[1].indices
    expected = pose.copy(), indices.copy()
    with pytest.raises(ValueError):
        pose[0, 0] = 2.0
    del detection  # the views keep the detection alive
    np.testing.assert_array_equal(pose, expected[0])
    np.testing.assert_array_equal(indices, expected[1])


def test_organized_and_unorganized_inputs_give_the_same_objects(scene_pcd):
    points, colors = primgrasp.read_cloud(scene_pcd)
    detector = primgrasp.Detector()
    organized = detector.detect(points, colors).to_dict(indices=True)
    flat = detector.detect(points.reshape(-1, 3), colors.reshape(-1)).to_dict(indices=True)
    assert organized["input"]["organized"] and not flat["input"]["organized"]
    assert (flat["input"]["width"], flat["input"]["height"]) == (320 * 240, 1)
    assert flat["objects"] == organized["objects"]
    assert len(flat["objects"]) == 2


def test_a_reused_detector_gives_each_frame_its_own_detection(scene_pcd, mug_pcd):
    detector = primgrasp.Detector()
    scene, _ = primgrasp.read_cloud(scene_pcd)
    mug, _ = primgrasp.read_cloud(mug_pcd)
    first = without_timing(detector.detect(scene).to_dict())
    assert without_timing(detector.detect(mug).to_dict()) != first
    assert without_timing(detector.detect(scene).to_dict()) == first
    assert without_timing(primgrasp.Detector().detect(scene).to_dict()) == first


def test_a_config_dict_is_the_config_file(scene_pcd, work_dir):
    (work_dir / "franka.yaml").write_text("robot: franka_hand\nclustering: {min_points: 60}\n")
    from_file = primgrasp.Detector(work_dir / "franka.yaml")
    from_dict = primgrasp.Detector({"robot": "franka_hand", "clustering": {"min_points": 60}})
    assert from_dict.config == from_file.config
    assert from_dict.config["clustering"]["min_points"] == 60
    a = from_file.detect_file(scene_pcd).to_dict()
    b = from_dict.detect_file(scene_pcd).to_dict()
    assert a["robot"]["name"] == "franka_hand"
    assert a["config"]["digest"] == b["config"]["digest"]
    assert a["objects"] == b["objects"]


def test_plugins_lists_the_loaded_plugins():
    found = {(p["kind"], p["name"]) for p in primgrasp.plugins()}
    for expected in [("primitive", "sphere"), ("primitive", "cylinder"), ("primitive", "box"),
                     ("robot", "parallel_gripper"), ("robot", "mico"),
                     ("intent_scorer", "goal_inference"), ("segmenter", "euclidean")]:
        assert expected in found
    listing = run_cli("plugins").stdout
    for p in primgrasp.plugins():
        assert " %s " % p["name"] in listing and p["file"] in listing


def test_save_writes_the_cli_text(scene_pcd, work_dir):
    detection = primgrasp.Detector().detect_file(scene_pcd)
    detection.save(work_dir / "saved.json", indices=True)
    assert (work_dir / "saved.json").read_text() == detection.to_json(indices=True)
    back = primgrasp.read_detection(work_dir / "saved.json")
    ours, theirs = detection.to_dict()["objects"], back.to_dict()["objects"]
    assert [(o["primitive"]["params"], o["grasps"]) for o in theirs] == [
        (o["primitive"]["params"], o["grasps"]) for o in ours]


def test_a_can_wider_than_the_gripper_says_why_side_and_top_are_missing(scene_pcd):
    # Omega 6 cm < the can's 7 cm: Table III's pinch instead of side and top.
    detection = primgrasp.Detector({"parallel_gripper": {"max_opening": 0.06}}).detect_file(scene_pcd)
    can = detection.objects[0]
    assert can.primitive.type == "cylinder"
    assert [g.label for g in can.grasps] == ["pinch"]
    assert [(m.label, m.reason) for m in can.missing_grasps] == \
        [("side", "wider_than_gripper"), ("top", "wider_than_gripper")]
    assert "Omega 0.060 m" in can.missing_grasps[0].message
    assert detection.to_dict()["objects"][0]["missing_grasps"][1]["label"] == "top"
