//! Typed ids. `==` on ids means identity within one body, never equal geometry.

macro_rules! typed_id {
    ($(#[$m:meta])* $name:ident) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize)]
        pub struct $name(u32);

        impl $name {
            pub fn new(i: usize) -> Self {
                $name(i as u32)
            }
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }
    };
}

typed_id!(
    /// A vertex of a body.
    VertexId
);
typed_id!(
    /// An edge of a body.
    EdgeId
);
typed_id!(
    /// A use of an edge by a loop (carries the pcurve).
    CoedgeId
);
typed_id!(
    /// A closed loop of coedges bounding a face.
    LoopId
);
typed_id!(
    /// A face of a body.
    FaceId
);
typed_id!(
    /// A connected set of faces.
    ShellId
);
typed_id!(
    /// A solid: an outer shell and voids.
    SolidId
);
