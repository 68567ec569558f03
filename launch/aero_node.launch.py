"""Launch hipex_ros aero_node with config/aero_node.yaml (for ROS 2 installs)."""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    """Return the launch description: one aero_node with a params file and a mesh path."""
    default_params = os.path.join(get_package_share_directory("hipex_ros"), "config",
                                  "aero_node.yaml")
    params_file = LaunchConfiguration("params_file")
    mesh_path = LaunchConfiguration("mesh_path")
    return LaunchDescription([
        DeclareLaunchArgument("params_file", default_value=default_params,
                              description="parameters of aero_node (YAML)"),
        DeclareLaunchArgument("mesh_path", default_value="",
                              description="STL mesh; empty: the bundled default vehicle"),
        Node(package="hipex_ros", executable="aero_node", name="aero_node", output="screen",
             emulate_tty=True, parameters=[params_file, {"mesh_path": mesh_path}]),
    ])
