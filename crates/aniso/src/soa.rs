//! Structure-of-arrays columns: what renderers hand over per tile. Borrowed ([`Soa3`],
//! [`Soa3Mut`], [`ShadingBatch`]) and owned ([`Soa3Buf`], [`ShadingBuf`]).
//!
//! Slices may have any alignment and any length; the batch functions check the lengths.

use glam::Vec3;

use crate::error::BatchError;

/// Three slices holding the `x`, `y` and `z` components of a run of vectors.
#[derive(Debug, Clone, Copy)]
pub struct Soa3<'a> {
    /// The `x` components.
    pub x: &'a [f32],
    /// The `y` components.
    pub y: &'a [f32],
    /// The `z` components.
    pub z: &'a [f32],
}

impl<'a> Soa3<'a> {
    /// Borrows three component slices.
    pub fn new(x: &'a [f32], y: &'a [f32], z: &'a [f32]) -> Self {
        Self { x, y, z }
    }

    /// The vector at `index`.
    #[inline]
    pub fn get(&self, index: usize) -> Vec3 {
        Vec3::new(self.x[index], self.y[index], self.z[index])
    }

    pub(crate) fn check(&self, names: [&'static str; 3], expected: usize) -> Result<(), BatchError> {
        for (name, slice) in names.into_iter().zip([self.x, self.y, self.z]) {
            check_length(name, slice.len(), expected)?;
        }
        Ok(())
    }
}

/// Mutable `x`, `y`, `z` (or `r`, `g`, `b`) output slices.
#[derive(Debug)]
pub struct Soa3Mut<'a> {
    /// The `x` (red) components.
    pub x: &'a mut [f32],
    /// The `y` (green) components.
    pub y: &'a mut [f32],
    /// The `z` (blue) components.
    pub z: &'a mut [f32],
}

impl<'a> Soa3Mut<'a> {
    /// Borrows three mutable component slices.
    pub fn new(x: &'a mut [f32], y: &'a mut [f32], z: &'a mut [f32]) -> Self {
        Self { x, y, z }
    }

    /// Stores `value` at `index`.
    #[inline]
    pub fn set(&mut self, index: usize, value: Vec3) {
        self.x[index] = value.x;
        self.y[index] = value.y;
        self.z[index] = value.z;
    }

    pub(crate) fn check(&self, names: [&'static str; 3], expected: usize) -> Result<(), BatchError> {
        for (name, length) in names.into_iter().zip([self.x.len(), self.y.len(), self.z.len()]) {
            check_length(name, length, expected)?;
        }
        Ok(())
    }
}

pub(crate) fn check_length(name: &'static str, found: usize, expected: usize) -> Result<(), BatchError> {
    if found == expected { Ok(()) } else { Err(BatchError::LengthMismatch { name, expected, found }) }
}

/// The inputs of a batch of shading points: normal, brush tangent, direction to the light
/// and direction to the eye, none of them needing unit length.
#[derive(Debug, Clone, Copy)]
pub struct ShadingBatch<'a> {
    /// Surface normals `N`.
    pub normal: Soa3<'a>,
    /// Brush tangents (projected into the tangent plane by the models).
    pub tangent: Soa3<'a>,
    /// Directions to the light `L`.
    pub light: Soa3<'a>,
    /// Directions to the eye `E`.
    pub view: Soa3<'a>,
}

impl<'a> ShadingBatch<'a> {
    /// The points from `start` on (for an unaligned start, say).
    pub fn skip(&self, start: usize) -> ShadingBatch<'a> {
        let skip = |soa: Soa3<'a>| Soa3::new(&soa.x[start..], &soa.y[start..], &soa.z[start..]);
        ShadingBatch {
            normal: skip(self.normal),
            tangent: skip(self.tangent),
            light: skip(self.light),
            view: skip(self.view),
        }
    }
}

impl ShadingBatch<'_> {
    /// The batch length: that of `normal.x`, after checking every other slice against it.
    pub fn checked_len(&self) -> Result<usize, BatchError> {
        let n = self.normal.x.len();
        self.normal.check(["normal.x", "normal.y", "normal.z"], n)?;
        self.tangent.check(["tangent.x", "tangent.y", "tangent.z"], n)?;
        self.light.check(["light.x", "light.y", "light.z"], n)?;
        self.view.check(["view.x", "view.y", "view.z"], n)?;
        Ok(n)
    }
}

/// Owned `x`, `y`, `z` columns: the storage behind a [`Soa3`] or a [`Soa3Mut`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Soa3Buf {
    /// The `x` components.
    pub x: Vec<f32>,
    /// The `y` components.
    pub y: Vec<f32>,
    /// The `z` components.
    pub z: Vec<f32>,
}

impl Soa3Buf {
    /// `n` zero vectors.
    pub fn zeros(n: usize) -> Self {
        Self { x: vec![0.0; n], y: vec![0.0; n], z: vec![0.0; n] }
    }

    /// Empty columns with room for `n` vectors.
    pub fn with_capacity(n: usize) -> Self {
        Self { x: Vec::with_capacity(n), y: Vec::with_capacity(n), z: Vec::with_capacity(n) }
    }

    /// Appends a vector.
    #[inline]
    pub fn push(&mut self, v: Vec3) {
        self.x.push(v.x);
        self.y.push(v.y);
        self.z.push(v.z);
    }

    /// Number of vectors.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Removes every vector, keeping the storage.
    pub fn clear(&mut self) {
        self.x.clear();
        self.y.clear();
        self.z.clear();
    }

    /// `n` zero vectors in the storage already held (for an output batch).
    pub fn reset_zeros(&mut self, n: usize) {
        for column in [&mut self.x, &mut self.y, &mut self.z] {
            column.clear();
            column.resize(n, 0.0);
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The vector at `index`.
    #[inline]
    pub fn get(&self, index: usize) -> Vec3 {
        Vec3::new(self.x[index], self.y[index], self.z[index])
    }

    /// Borrowed columns.
    pub fn as_soa(&self) -> Soa3<'_> {
        Soa3::new(&self.x, &self.y, &self.z)
    }

    /// Borrowed mutable columns.
    pub fn as_soa_mut(&mut self) -> Soa3Mut<'_> {
        Soa3Mut::new(&mut self.x, &mut self.y, &mut self.z)
    }
}

impl FromIterator<Vec3> for Soa3Buf {
    fn from_iter<I: IntoIterator<Item = Vec3>>(iter: I) -> Self {
        let mut buf = Self::default();
        iter.into_iter().for_each(|v| buf.push(v));
        buf
    }
}

/// Owned shading inputs: the storage behind a [`ShadingBatch`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ShadingBuf {
    /// Surface normals `N`.
    pub normal: Soa3Buf,
    /// Brush tangents.
    pub tangent: Soa3Buf,
    /// Directions to the light `L`.
    pub light: Soa3Buf,
    /// Directions to the eye `E`.
    pub view: Soa3Buf,
}

impl ShadingBuf {
    /// Empty columns with room for `n` points.
    pub fn with_capacity(n: usize) -> Self {
        let columns = || Soa3Buf::with_capacity(n);
        Self { normal: columns(), tangent: columns(), light: columns(), view: columns() }
    }

    /// Appends one shading point.
    #[inline]
    pub fn push(&mut self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) {
        self.normal.push(normal);
        self.tangent.push(tangent);
        self.light.push(light);
        self.view.push(view);
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.normal.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.normal.is_empty()
    }

    /// Removes every point, keeping the storage.
    pub fn clear(&mut self) {
        for columns in [&mut self.normal, &mut self.tangent, &mut self.light, &mut self.view] {
            columns.clear();
        }
    }

    /// The twelve component columns: normal, tangent, light, view; `x`, `y`, `z` each.
    pub fn columns(&self) -> [&Vec<f32>; 12] {
        let [n, t, l, v] = [&self.normal, &self.tangent, &self.light, &self.view];
        [&n.x, &n.y, &n.z, &t.x, &t.y, &t.z, &l.x, &l.y, &l.z, &v.x, &v.y, &v.z]
    }

    /// [`Self::columns`], mutable.
    pub fn columns_mut(&mut self) -> [&mut Vec<f32>; 12] {
        let [n, t, l, v] = [&mut self.normal, &mut self.tangent, &mut self.light, &mut self.view];
        [
            &mut n.x, &mut n.y, &mut n.z, &mut t.x, &mut t.y, &mut t.z, &mut l.x, &mut l.y, &mut l.z, &mut v.x,
            &mut v.y, &mut v.z,
        ]
    }

    /// The points as a borrowed batch.
    pub fn batch(&self) -> ShadingBatch<'_> {
        ShadingBatch {
            normal: self.normal.as_soa(),
            tangent: self.tangent.as_soa(),
            light: self.light.as_soa(),
            view: self.view.as_soa(),
        }
    }
}
