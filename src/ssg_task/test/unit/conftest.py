import json
import os
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
RESOURCES = os.path.join(HERE, "resources")


def fixture_world(margin=0.05):
    from ssg_task.task_world import TaskWorld
    with open(os.path.join(RESOURCES, "two_robots.yaml")) as f:
        scene = yaml.safe_load(f)
    with open(os.path.join(RESOURCES, "two_robots_reach.json")) as f:
        reach = json.load(f)
    return TaskWorld(scene, reach, margin)


def fixture_kb(temporal=True):
    from ssg_task.knowledge_base import KnowledgeBase
    from ssg_task.planning import domain_file
    with open(domain_file(temporal)) as f:
        kb = KnowledgeBase(f.read())
    fixture_world().fill(kb)
    return kb
