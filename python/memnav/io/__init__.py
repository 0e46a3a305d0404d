"""File formats: ROS map_server maps."""

from .ros_map import (RosMap, grid_to_ros_map, load_ros_map, read_ros_map, ros_map_into_grid, save_ros_map,
                      write_ros_map)

__all__ = ["RosMap", "read_ros_map", "write_ros_map", "load_ros_map", "save_ros_map", "grid_to_ros_map",
           "ros_map_into_grid"]
