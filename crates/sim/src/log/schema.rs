//! The JSON schemas of the log's channels: the subset of the Foxglove schemas gaitmix writes,
//! with Foxglove's field names, and gaitmix's own.

use serde_json::{Value, json};

pub(crate) fn schema_for(name: &str) -> Value {
    match name {
        "std_msgs/String" => json!({
            "title": "std_msgs/String",
            "description": "The robot description (URDF XML)",
            "type": "object",
            "properties": { "data": { "type": "string", "description": "URDF XML" } },
            "required": ["data"]
        }),
        "foxglove.FrameTransforms" => json!({
            "title": "foxglove.FrameTransforms",
            "description": "An array of FrameTransform messages",
            "type": "object",
            "properties": {
                "transforms": {
                    "type": "array",
                    "items": frame_transform_schema(),
                    "description": "Array of transforms"
                }
            },
            "required": ["transforms"]
        }),
        "gaitmix.JointState" => json!({
            "title": "gaitmix.JointState",
            "description": "Measured and commanded joint angles",
            "type": "object",
            "properties": {
                "timestamp": time_schema("Sim time"),
                "name": string_array_schema("Joint names"),
                "position": number_array_schema("Measured joint angles, rad"),
                "target": number_array_schema("Commanded joint angles, rad")
            },
            "required": ["timestamp", "name", "position", "target"]
        }),
        "foxglove.PoseInFrame" => json!({
            "title": "foxglove.PoseInFrame",
            "description": "A timestamped pose for an object or reference frame in 3D space",
            "type": "object",
            "properties": {
                "timestamp": time_schema("Timestamp of pose"),
                "frame_id": { "type": "string", "description": "Frame of reference for pose position and orientation" },
                "pose": pose_schema("Pose in 3D space")
            },
            "required": ["timestamp", "frame_id", "pose"]
        }),
        "gaitmix.Zmp" => json!({
            "title": "gaitmix.Zmp",
            "description": "Reference and measured zero-moment point on the ground, world frame, m",
            "type": "object",
            "properties": {
                "timestamp": time_schema("Sim time"),
                "reference": xy_schema("Reference ZMP"),
                "measured": {
                    "oneOf": [xy_schema("Measured ZMP"), { "type": "null" }],
                    "description": "Measured ZMP, null when the robot is not on the ground"
                }
            },
            "required": ["timestamp", "reference", "measured"]
        }),
        "foxglove.SceneUpdate" => json!({
            "title": "foxglove.SceneUpdate",
            "description": "An update to the entities displayed in a 3D scene",
            "type": "object",
            "properties": {
                "deletions": {
                    "type": "array",
                    "items": scene_entity_deletion_schema(),
                    "description": "Scene entities to delete"
                },
                "entities": {
                    "type": "array",
                    "items": scene_entity_schema(),
                    "description": "Scene entities to add or replace"
                }
            },
            "required": ["deletions", "entities"]
        }),
        "gaitmix.StepEvent" => json!({
            "title": "gaitmix.StepEvent",
            "description": "A step event with its commanded and achieved footprints",
            "type": "object",
            "properties": {
                "timestamp": time_schema("Sim time"),
                "index": { "type": "integer", "minimum": 0, "description": "Step index" },
                "kind": { "type": "string", "description": "Kind of event" },
                "foot": { "type": "string", "description": "Swing foot" },
                "commanded": footprint_schema("Commanded footprint"),
                "achieved": {
                    "oneOf": [footprint_schema("Achieved footprint"), { "type": "null" }],
                    "description": "Achieved footprint, null until the foot has landed"
                },
                "refused": {
                    "type": "object",
                    "description": "A refused footprint (kind \"refused\", index 0): which and why",
                    "properties": {
                        "footprint": {
                            "type": "integer",
                            "minimum": 0,
                            "description": "0-based [[step]] index, or the tick of a timeline's footprint"
                        },
                        "reason": { "type": "string", "description": "Why the generator refused it" }
                    },
                    "required": ["footprint", "reason"]
                }
            },
            "required": ["timestamp", "index", "kind", "foot", "commanded", "achieved"]
        }),
        "foxglove.JointStates" => json!({
            "title": "foxglove.JointStates",
            "description": "The state of a set of joints at a given time",
            "type": "object",
            "properties": {
                "timestamp": time_schema("Timestamp of the joint states"),
                "joints": {
                    "type": "array",
                    "items": {
                        "title": "foxglove.JointState",
                        "type": "object",
                        "properties": {
                            "name": { "type": "string", "description": "Joint name" },
                            "position": number_schema("Joint position, rad")
                        },
                        "required": ["name", "position"]
                    },
                    "description": "Joint states"
                }
            },
            "required": ["timestamp", "joints"]
        }),
        "foxglove.Point3InFrame" => json!({
            "title": "foxglove.Point3InFrame",
            "description": "A timestamped point for a position in 3D space",
            "type": "object",
            "properties": {
                "timestamp": time_schema("Timestamp of point"),
                "frame_id": { "type": "string", "description": "Frame of reference for point position" },
                "point": xyz_schema("foxglove.Point3", "Point in 3D space")
            },
            "required": ["timestamp", "frame_id", "point"]
        }),
        _ => json!({ "type": "object" }),
    }
}

fn time_schema(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "time",
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        },
        "description": description
    })
}

fn duration_schema(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "duration",
        "properties": {
            "sec": { "type": "integer" },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        },
        "description": description
    })
}

fn number_schema(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

fn number_array_schema(description: &str) -> Value {
    json!({ "type": "array", "items": { "type": "number" }, "description": description })
}

fn string_array_schema(description: &str) -> Value {
    json!({ "type": "array", "items": { "type": "string" }, "description": description })
}

/// An object of numbers, `fields` as (key, description), each one required; with a `title`
/// where it is a Foxglove schema of its own. (serde_json's objects keep their keys sorted, so
/// the schema's text is the same whatever the order they are built in.)
fn numbers_schema(title: Option<&str>, description: &str, fields: &[(&str, &str)]) -> Value {
    let properties: serde_json::Map<String, Value> = fields
        .iter()
        .map(|(key, d)| (key.to_string(), number_schema(d)))
        .collect();
    let required: Vec<&str> = fields.iter().map(|(key, _)| *key).collect();
    let mut s = json!({
        "description": description,
        "type": "object",
        "properties": properties,
        "required": required
    });
    if let Some(t) = title {
        s["title"] = json!(t);
    }
    s
}

fn xyz_schema(title: &str, description: &str) -> Value {
    let axes = [
        ("x", "x coordinate"),
        ("y", "y coordinate"),
        ("z", "z coordinate"),
    ];
    numbers_schema(Some(title), description, &axes)
}

fn vector3_schema(description: &str) -> Value {
    xyz_schema("foxglove.Vector3", description)
}

fn quaternion_schema(description: &str) -> Value {
    let parts = [
        ("x", "x value"),
        ("y", "y value"),
        ("z", "z value"),
        ("w", "w value"),
    ];
    numbers_schema(Some("foxglove.Quaternion"), description, &parts)
}

fn pose_schema(description: &str) -> Value {
    json!({
        "title": "foxglove.Pose",
        "description": description,
        "type": "object",
        "properties": {
            "position": vector3_schema("Point denoting position in 3D space"),
            "orientation": quaternion_schema("Quaternion denoting orientation in 3D space")
        },
        "required": ["position", "orientation"]
    })
}

fn color_schema(description: &str) -> Value {
    let channels = [
        ("r", "Red value between 0 and 1"),
        ("g", "Green value between 0 and 1"),
        ("b", "Blue value between 0 and 1"),
        ("a", "Alpha value between 0 and 1"),
    ];
    numbers_schema(Some("foxglove.Color"), description, &channels)
}

fn xy_schema(description: &str) -> Value {
    numbers_schema(
        None,
        description,
        &[("x", "World x, m"), ("y", "World y, m")],
    )
}

fn footprint_schema(description: &str) -> Value {
    let pose = [
        ("x", "World x, m"),
        ("y", "World y, m"),
        ("yaw", "Yaw about world z, rad"),
    ];
    numbers_schema(None, description, &pose)
}

fn frame_transform_schema() -> Value {
    json!({
        "title": "foxglove.FrameTransform",
        "description": "A transform between two reference frames in 3D space",
        "type": "object",
        "properties": {
            "timestamp": time_schema("Timestamp of transform"),
            "parent_frame_id": { "type": "string", "description": "Name of the parent frame" },
            "child_frame_id": { "type": "string", "description": "Name of the child frame" },
            "translation": vector3_schema("Translation component of the transform"),
            "rotation": quaternion_schema("Rotation component of the transform")
        },
        "required": ["timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"]
    })
}

fn scene_entity_deletion_schema() -> Value {
    json!({
        "title": "foxglove.SceneEntityDeletion",
        "description": "Command to remove previously published entities",
        "type": "object",
        "properties": {
            "timestamp": time_schema("Timestamp of the deletion"),
            "type": {
                "title": "foxglove.SceneEntityDeletionType",
                "description": "Type of deletion action to perform",
                "oneOf": [
                    { "title": "MATCHING_ID", "const": 0, "description": "Delete the existing entity on the same topic that has the provided `id`" },
                    { "title": "ALL", "const": 1, "description": "Delete all existing entities on the same topic" }
                ]
            },
            "id": { "type": "string", "description": "Identifier which must match if `type` is `MATCHING_ID`" }
        },
        "required": ["timestamp", "type", "id"]
    })
}

fn unused_primitives_schema(description: &str) -> Value {
    json!({ "type": "array", "items": { "type": "object" }, "description": description })
}

fn scene_entity_schema() -> Value {
    // A cube or a sphere: a pose, a size along each axis and a colour.
    let solid = |title: &str, description: &str, what: &str, size: &str| {
        json!({
            "title": title,
            "description": description,
            "type": "object",
            "properties": {
                "pose": pose_schema(&format!(
                    "Position of the center of the {what} and orientation of the {what}"
                )),
                "size": vector3_schema(size),
                "color": color_schema(&format!("Color of the {what}"))
            },
            "required": ["pose", "size", "color"]
        })
    };
    let cube = solid(
        "foxglove.CubePrimitive",
        "A primitive representing a cube or rectangular prism",
        "cube",
        "Size of the cube along each axis",
    );
    let sphere = solid(
        "foxglove.SpherePrimitive",
        "A primitive representing a sphere or ellipsoid",
        "sphere",
        "Size (diameter) of the sphere along each axis",
    );
    let line = json!({
        "title": "foxglove.LinePrimitive",
        "description": "A primitive representing a series of points connected by lines",
        "type": "object",
        "properties": {
            "type": {
                "title": "foxglove.LineType",
                "description": "Drawing primitive to use for lines",
                "oneOf": [
                    { "title": "LINE_STRIP", "const": 0, "description": "Connected line segments: 0-1, 1-2, ..., (n-1)-n" },
                    { "title": "LINE_LOOP", "const": 1, "description": "Closed polygon: 0-1, 1-2, ..., (n-1)-n, n-0" },
                    { "title": "LINE_LIST", "const": 2, "description": "Individual line segments: 0-1, 2-3, 4-5, ..." }
                ]
            },
            "pose": pose_schema("Origin of lines relative to reference frame"),
            "thickness": number_schema("Line thickness"),
            "scale_invariant": { "type": "boolean", "description": "Whether `thickness` is in screen pixels (true) or world units (false)" },
            "points": {
                "type": "array",
                "items": xyz_schema("foxglove.Point3", "A point representing a position in 3D space"),
                "description": "Points along the line"
            },
            "color": color_schema("Solid color to use for the whole line. Ignored if `colors` is non-empty."),
            "colors": {
                "type": "array",
                "items": color_schema("A color in RGBA format"),
                "description": "Per-point colors (if non-empty, must have the same length as `points`)."
            },
            "indices": {
                "type": "array",
                "items": { "type": "integer", "minimum": 0 },
                "description": "Indices into the `points` and `colors` attribute arrays"
            }
        },
        "required": ["type", "pose", "thickness", "scale_invariant", "points", "color", "colors", "indices"]
    });
    json!({
        "title": "foxglove.SceneEntity",
        "description": "A visual element in a 3D scene",
        "type": "object",
        "properties": {
            "timestamp": time_schema("Timestamp of the entity"),
            "frame_id": { "type": "string", "description": "Frame of reference" },
            "id": { "type": "string", "description": "Identifier for the entity. A entity will replace any prior entity on the same topic with the same `id`." },
            "lifetime": duration_schema("Length of time (relative to `timestamp`) after which the entity should be automatically removed. Zero value indicates the entity should remain visible until it is replaced or deleted."),
            "frame_locked": { "type": "boolean", "description": "Whether the entity should keep its location in the fixed frame (false) or follow the frame specified in `frame_id` as it moves relative to the fixed frame (true)" },
            "metadata": {
                "type": "array",
                "items": {
                    "title": "foxglove.KeyValuePair",
                    "description": "A key with its associated value",
                    "type": "object",
                    "properties": {
                        "key": { "type": "string", "description": "Key" },
                        "value": { "type": "string", "description": "Value" }
                    },
                    "required": ["key", "value"]
                },
                "description": "Additional user-provided metadata associated with the entity. Keys must be unique."
            },
            "arrows": unused_primitives_schema("Arrow primitives (foxglove.ArrowPrimitive; unused by gaitmix)"),
            "cubes": { "type": "array", "items": cube, "description": "Cube primitives" },
            "spheres": { "type": "array", "items": sphere, "description": "Sphere primitives" },
            "cylinders": unused_primitives_schema("Cylinder primitives (foxglove.CylinderPrimitive; unused by gaitmix)"),
            "lines": { "type": "array", "items": line, "description": "Line primitives" },
            "triangles": unused_primitives_schema("Triangle list primitives (foxglove.TriangleListPrimitive; unused by gaitmix)"),
            "texts": unused_primitives_schema("Text primitives (foxglove.TextPrimitive; unused by gaitmix)"),
            "models": unused_primitives_schema("Model primitives (foxglove.ModelPrimitive; unused by gaitmix)")
        },
        "required": [
            "timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows",
            "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"
        ]
    })
}
