"""
Rosbag processing and replay (rosbags library): offline evaluation and live replay of bags.

hipex_ros.bag.process evaluates a recorded flight offline (`hipex bag`);
hipex_ros.bag.replay publishes a bag's messages with rclpy (`hipex replay`);
hipex_ros.bag.example builds the bundled example bag.
"""

from hipex_ros.bag.example import example_bag_path
from hipex_ros.bag.process import (
    node_config, process_bag, ProcessedBag, read_bag_inputs, write_output_bag,
    write_output_table)

__all__ = [
    "example_bag_path",
    "node_config",
    "process_bag",
    "ProcessedBag",
    "read_bag_inputs",
    "write_output_bag",
    "write_output_table",
]
