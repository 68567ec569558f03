"""
What the viscous model takes from the mesh: running lengths and the nose radius.

Running length (an approximation of the distance travelled along a streamline, which a
local-inclination method does not trace): x_i = ((p_lead - c_i) . d) / max(cos theta_i, 0.1),
d the direction of flight in body axes (the air comes from +d), p_lead the mesh vertex most
upstream, of largest v . d (the
body's leading point for that flow direction), c_i the face centroid, theta_i the face
inclination (cos theta = d . t, t the face's tangential flow direction, so the division turns
the distance along d into one along the face, exactly on a flat plate at incidence); floored
at RUNNING_LENGTH_FLOOR times the body length along d.

Within a face the running length is linear in the position (the same rule at every point of
the face, its cos theta and the leading point shared), so a wall shear or heat-transfer
coefficient a x^p (the laminar p = -1/2; the turbulent law is not a power of x and has its
own mean, viscous.turbulent_mean) is integrated over the triangle exactly: for a linear
function x with corner values x_1 <= x_2 <= x_3 and any g of second antiderivative G (G'' =
g), the mean of g(x) over the triangle is twice the second divided difference G[x_1, x_2,
x_3] (the Hermite-Genocchi formula: de Boor, "A Practical Guide to Splines", 2001, ch. I,
over the simplex whose uniform density is that of the barycentric coordinates).
For the laminar x^(-1/2) that mean over x_c^(-1/2), x_c the centroid's running length, has a
closed form without cancellation (viscous.transition.laminar_mean_ratio), which multiplies
the centroid's coefficient.

Nose radius and nose cap.  Around the stagnation face s (the face most normal to the flow),
the least-squares sphere through the faces whose normal is 0 < psi_i <= 20 degrees from n_s
— on a sphere of radius R, c_i - c_s = R (n_i - n_s) — so R_n = sum (c_i - c_s) . (n_i - n_s)
/ sum |n_i - n_s|^2 (the normal-curvature estimate of surface meshes), fitted again over the
faces within CAP_TOLERANCE R_n of the first fit.  The nose is blunt (a sphere of centre
c_0 = c_s - R_n n_s) only with at least NOSE_MIN_FACES such faces whose normals turn both
ways about n_s; otherwise (a flat face to the flow, a sharp edge or apex, a cone or cylinder
flank, a concave neighbourhood) there is no blunt nose and R_n is NaN.  The cap is the set of
windward faces on that sphere: a face whose centroid lies within CAP_TOLERANCE R_n of the
sphere's point c_0 + R_n n_i of its own normal (`cap_faces`); there the arc from the
stagnation point along the surface is R_n phi, phi the angle of n_i from the flow, up to
pi R_n / 2 on the windward side.  A sphere-cone's cap ends where its flank begins (the flank's
centroids leave the sphere along the generators).  The limit: a face elsewhere that lies on
the same sphere with its normal radial counts too (no connectivity is traced).  A fitted
radius is clipped to [1e-3, 10] times the body's largest extent (a blunt heat shield's radius
exceeds the body's diameter: Apollo's is 1.2 of it).
"""

import numpy as np

#: Floor of the running length, as a fraction of the body length along the flow.
RUNNING_LENGTH_FLOOR = 1.0e-3
#: Floor of cos(theta) in the running length (faces nearly normal to the flow).
COS_FLOOR = 0.1
#: Largest normal angle from the stagnation face of the faces of the nose-radius estimate, rad.
NOSE_WINDOW_RAD = np.radians(20.0)
#: Fewest faces in that window for a sphere fit (three normals span the two curvatures).
NOSE_MIN_FACES = 3
#: Largest distance, over R_n, of a face centroid from the nose sphere's point of its normal:
#: the rms residual of a blunt nose's fit and the test of a cap face.
CAP_TOLERANCE = 0.05
#: Smallest ratio of the two principal moments of a nose's normal turns (`_nose_radius`).
NOSE_ISOTROPY = 0.2
#: Conditions x vertices (or faces) elements per block of the per-condition reductions.
BLOCK = 1 << 18


def _blocks(n_rows, n_cols):
    """Row slices of about BLOCK elements."""
    step = max(1, BLOCK // max(n_cols, 1))
    return [slice(r, min(n_rows, r + step)) for r in range(0, n_rows, step)]


def hull_vertices(vertices: np.ndarray) -> np.ndarray:
    """
    Vertices of the convex hull (scipy.spatial.ConvexHull), (H, 3); all of them if it fails.

    The extremes of v . d along any direction d are hull vertices, so `leading_offsets` needs
    only these.
    """
    try:
        from scipy.spatial import ConvexHull, QhullError
    except ImportError:  # pragma: no cover (scipy is a dependency)
        return vertices
    try:
        return vertices[ConvexHull(vertices).vertices]
    except (QhullError, ValueError):  # flat or degenerate point sets
        return vertices


def hull_of(vehicle) -> np.ndarray:
    """The vertices of the vehicle's convex hull (H, 3) (`hull_vertices`), cached per mesh."""
    return vehicle.cached("hull_vertices", lambda: hull_vertices(vehicle.vertices))


def largest_extent(vehicle) -> float:
    """The vehicle's largest extent along the body axes, m: the radius without a nose."""
    return vehicle.cached("largest_extent", lambda: float(np.ptp(vehicle.vertices, axis=0).max()))


def leading_offsets(vertices: np.ndarray, direction: np.ndarray):
    """
    Upstream-most vertex projection and body length along each flow direction.

    Parameters
    ----------
    vertices : (V, 3) float
        Mesh vertices (or only those of its convex hull, `hull_vertices`), m.
    direction : (C, 3) float
        Unit directions of flight d, body axes (the air comes from +d).

    Returns
    -------
    lead : (C,) float
        max_v (v . d), m (d points upstream).
    length : (C,) float
        max_v (v . d) - min_v (v . d), m.

    """
    if direction.shape[0] * vertices.shape[0] <= BLOCK:  # one block (the live case)
        proj = direction @ vertices.T
        lead = proj.max(axis=1)
        return lead, lead - proj.min(axis=1)
    lead = np.empty(direction.shape[0])
    top = np.empty(direction.shape[0])
    for rows in _blocks(direction.shape[0], vertices.shape[0]):  # blocks of conditions
        proj = direction[rows] @ vertices.T
        lead[rows], top[rows] = proj.max(axis=1), proj.min(axis=1)
    return lead, lead - top


def running_length(centroid_proj, lead, length, cos_theta):
    """
    Running length x_i, m (module docstring), broadcast.

    Parameters
    ----------
    centroid_proj : (C, F) float
        c_i . d, m.
    lead, length : (C, 1) float
        `leading_offsets` of the conditions.
    cos_theta : (C, F) float
        Cosine of the face inclination, >= 0.

    Returns
    -------
    (C, F) float
        x_i >= RUNNING_LENGTH_FLOOR * length.

    """
    along = (lead - centroid_proj) / np.maximum(cos_theta, COS_FLOOR)
    return np.maximum(along, RUNNING_LENGTH_FLOOR * length)


def corner_running_lengths(corner_proj, lead, cos_theta):
    """
    Running lengths of the three corners of each face, m, unfloored and >= 0, (C, F, 3).

    corner_proj (C, F, 3): v_k . d of each face's corners; lead (C, 1); cos_theta (C, F).
    """
    along = (lead[..., None] - corner_proj) / np.maximum(cos_theta, COS_FLOOR)[..., None]
    return np.maximum(along, 0.0)


def nose_sphere(mesh, stagnation_face: np.ndarray):
    """
    The blunt nose at each stagnation face: its radius and sphere centre (module docstring).

    Parameters
    ----------
    mesh : Mesh
        Body mesh (normals, centroids, vertices).
    stagnation_face : (C,) int
        Index of each condition's stagnation face.

    Returns
    -------
    radius : (C,) float
        R_n, m; NaN where the faces about the stagnation face are not a sphere (no blunt nose).
    centre : (C, 3) float
        c_s - R_n n_s, the centre of the nose sphere, m (NaN without a blunt nose).

    """
    radii, known, centres = nose_cache(mesh)
    stagnation_face = np.asarray(stagnation_face, dtype=np.int64)
    if not known[stagnation_face].all():
        missing = np.unique(stagnation_face[~known[stagnation_face]])
        radii[missing] = _nose_radius(mesh, missing)
        centres[missing] = (mesh.centroids[missing]
                            - radii[missing, None] * mesh.normals[missing])
        known[missing] = True
    radius = radii[stagnation_face]
    centre = centres[stagnation_face]
    return radius, centre


def nose_cache(mesh):
    """
    The mesh's per-face nose spheres (`nose_sphere`): radii (F,), known (F,) bool, centres (F, 3).

    NaN until a face is asked for as a stagnation face (the live case: once), then R_n (NaN:
    no blunt nose) and the sphere's centre.
    """
    cache = mesh._cache.get("nose_sphere")
    if cache is None:
        cache = mesh._cache["nose_sphere"] = (np.full(mesh.n_faces, np.nan),
                                              np.zeros(mesh.n_faces, dtype=bool),
                                              np.full((mesh.n_faces, 3), np.nan))
    return cache


def nose_radius(mesh, stagnation_face: np.ndarray) -> np.ndarray:
    """R_n (C,) m at each stagnation face (C,) int, NaN without a blunt nose (`nose_sphere`)."""
    return nose_sphere(mesh, stagnation_face)[0]


def cap_faces(mesh, faces, centre, radius, sin_t):
    """
    (C, F) bool: the windward faces of `faces` (a slice) on each condition's nose sphere.

    A face is on the sphere of centre c_0 and radius R when its centroid is where the sphere
    has its normal: |c_i - c_0 - R n_i| <= CAP_TOLERANCE R (module docstring); centre (C, 3),
    radius (C, 1), NaN for no nose (then no face); sin_t (C, F).
    """
    gap = (mesh.centroids[faces][None, :, :] - centre[:, None, :]
           - radius[:, :, None] * mesh.normals[faces][None, :, :])
    gap2 = np.einsum("cfk,cfk->cf", gap, gap)
    return (sin_t > 0.0) & (gap2 <= np.square(CAP_TOLERANCE * radius))


def _sphere_fit(weights, offset, turn):
    """R = sum w (c_i - c_s) . (n_i - n_s) / sum w |n_i - n_s|^2 (U,), NaN where not convex."""
    dot = np.einsum("uf,ufk,ufk->u", weights, offset, turn)
    norm2 = np.einsum("uf,ufk,ufk->u", weights, turn, turn)
    found = (norm2 > 0.0) & (dot > 0.0)
    return np.where(found, dot / np.where(found, norm2, 1.0), np.nan)


def _nose_radius(mesh, faces):
    """
    The fitted R_n of distinct faces (U,), NaN where no blunt nose (module docstring).

    Fitted over the window's faces, then again over those of them within CAP_TOLERANCE R_n
    of the first sphere (a shoulder or a flank in the window is not the nose); a nose has at
    least NOSE_MIN_FACES such faces whose normals turn both ways about n_s (the smaller
    principal moment of their tangential turns n_i - n_s at least NOSE_ISOTROPY of the
    larger: a cone or a cylinder turns its normals one way only).
    """
    extent = float(np.ptp(mesh.vertices, axis=0).max())
    radius = np.full(faces.shape[0], np.nan)
    normals, centroids = mesh.normals, mesh.centroids
    for rows in _blocks(faces.shape[0], 3 * mesh.n_faces):  # blocks of distinct faces
        n_s, c_s = normals[faces[rows]], centroids[faces[rows]]
        cos_psi = n_s @ normals.T                                       # (U, F)
        near = ((cos_psi < 1.0 - 1e-15) & (cos_psi >= np.cos(NOSE_WINDOW_RAD))).astype(float)
        offset = centroids[None, :, :] - c_s[:, None, :]                # c_i - c_s
        turn = normals[None, :, :] - n_s[:, None, :]                    # n_i - n_s
        first = _sphere_fit(near, offset, turn)
        gap = offset - first[:, None, None] * turn
        kept = near * (np.einsum("ufk,ufk->uf", gap, gap)
                       <= np.square(CAP_TOLERANCE * first)[:, None])
        fit = _sphere_fit(kept, offset, turn)
        tangential = turn - np.einsum("ufk,uk->uf", turn, n_s)[:, :, None] * n_s[:, None, :]
        moments = np.linalg.eigvalsh(np.einsum("uf,ufj,ufk->ujk", kept, tangential,
                                               tangential))            # ascending
        blunt = ((kept.sum(axis=1) >= NOSE_MIN_FACES) & np.isfinite(fit)
                 & (moments[:, 1] >= NOSE_ISOTROPY * moments[:, 2]))
        radius[rows] = np.where(blunt, np.clip(fit, 1e-3 * extent, 10.0 * extent), np.nan)
    return radius
