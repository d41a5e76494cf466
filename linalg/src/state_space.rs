//! Linear systems `ẋ = A x + B u` (or `x' = A x + B u`), `y = C x + D u`, and their series connection.
use nalgebra::DMatrix;

/// A linear system: continuous `ẋ = A x + B u` or discrete `x' = A x + B u`, `y = C x + D u`.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// State matrix `A` [n × n].
    pub a: DMatrix<f64>,
    /// Input matrix `B` [n × m].
    pub b: DMatrix<f64>,
    /// Output matrix `C` [p × n].
    pub c: DMatrix<f64>,
    /// Feedthrough `D` [p × m].
    pub d: DMatrix<f64>,
}

impl StateSpace {
    /// `next` fed by this system's output: `y = next(self(u))`.
    pub fn then(&self, next: &Self) -> Self {
        let (n1, n2) = (self.a.nrows(), next.a.nrows());
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(&self.a);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&next.a);
        a.view_mut((n1, 0), (n2, n1))
            .copy_from(&(&next.b * &self.c));
        let mut b = DMatrix::zeros(n1 + n2, self.b.ncols());
        b.view_mut((0, 0), (n1, self.b.ncols())).copy_from(&self.b);
        b.view_mut((n1, 0), (n2, self.b.ncols()))
            .copy_from(&(&next.b * &self.d));
        let mut c = DMatrix::zeros(next.c.nrows(), n1 + n2);
        c.view_mut((0, 0), (next.c.nrows(), n1))
            .copy_from(&(&next.d * &self.c));
        c.view_mut((0, n1), (next.c.nrows(), n2)).copy_from(&next.c);
        Self {
            a,
            b,
            c,
            d: &next.d * &self.d,
        }
    }
}
