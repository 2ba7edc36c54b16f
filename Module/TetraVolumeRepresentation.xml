<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ParaView's unstructured-grid volume representation (all its properties, subproxies
         and its SI class) with the TetraVolume mapper and three more properties. -->
    <RepresentationProxy name="TetraVolumeRepresentation"
                         class="vtkTetraVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         si_class="vtkSIUnstructuredGridVolumeRepresentationProxy"
                         base_proxygroup="representations"
                         base_proxyname="UnstructuredGridVolumeRepresentation">
      <Documentation>
        Direct volume rendering of tetrahedral meshes with TetraVolume. Non-tetrahedral
        cells are tetrahedralized first, as for the Volume representation.
      </Documentation>
      <IntVectorProperty name="Method"
                         command="SetMethod"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto" />
          <Entry value="1" text="Ray Cast" />
          <Entry value="2" text="Cell Projection" />
          <Entry value="3" text="CPU Ray Cast" />
        </EnumerationDomain>
        <Documentation>
          Auto: the CPU ray caster where OpenGL is a software rasterizer (llvmpipe, softpipe,
          SWR, OSMesa) or where it was measured faster on the first frames, else GPU ray
          casting where it can run, else cell projection with a visibility sort.
          Ray Cast: GPU ray casting through face adjacency (Weiler et al. 2003).
          Cell Projection: view-independent cell projection (Weiler et al. 2003).
          CPU Ray Cast: the exact multithreaded CPU ray caster (no GPU needed).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Integration"
                         command="SetIntegrationMode"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto" />
          <Entry value="1" text="Constant" />
          <Entry value="2" text="Pre-Integrated" />
          <Entry value="3" text="Partial Pre-Integrated" />
          <Entry value="4" text="Exact" />
        </EnumerationDomain>
        <Documentation>
          How each cell's ray segment is integrated: Constant (averaged scalar),
          Pre-Integrated (Roettger et al. 2000 table), Partial Pre-Integrated (Moreland and
          Angel 2004), Exact (per transfer-function segment); Auto picks the cheapest that
          the transfer function needs.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BlendMode"
                         command="SetBlendMode"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Composite" />
          <Entry value="1" text="Maximum Intensity" />
          <Entry value="2" text="Minimum Intensity" />
          <Entry value="3" text="Average Intensity" />
          <Entry value="4" text="Additive" />
        </EnumerationDomain>
        <Documentation>
          How the samples along a ray combine, as for the Volume representation of image
          data (vtkVolumeMapper::BlendModes): Composite (emission and absorption),
          Maximum / Minimum Intensity (the transfer functions at the largest / smallest
          scalar on the ray), Average Intensity (colour times opacity averaged over the
          ray's length in the mesh), Additive (the integral of opacity), exact per cell.
          Ray Cast, Cell Projection and CPU Ray Cast draw every mode (Cell Projection
          without a visibility sort outside Composite); Auto ray casts them, or projects
          the cells where ray casting falls back (the reason is logged).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Shade"
                         command="SetShade"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Light the volume (vtkVolumeProperty::ShadeOn): the scalar gradient is the normal,
          flat per cell with Interpolation Nearest, smooth with Linear; the view's lights and
          the Ambient, Diffuse, Specular and Specular Power of the Lighting group. Every Method
          shades, with the same model (positional lights are refused).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Ambient" command="SetAmbient" number_of_elements="1"
                            default_values="0.0">
        <DoubleRangeDomain name="range" min="0" max="1" />
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Diffuse" command="SetDiffuse" number_of_elements="1"
                            default_values="1.0">
        <DoubleRangeDomain name="range" min="0" max="1" />
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Specular" command="SetSpecular" number_of_elements="1"
                            default_values="0.0">
        <DoubleRangeDomain name="range" min="0" max="1" />
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpecularPower" command="SetSpecularPower"
                            number_of_elements="1" default_values="100.0">
        <DoubleRangeDomain name="range" min="0" max="100" />
      </DoubleVectorProperty>
    </RepresentationProxy>

    <Extension name="UnstructuredGridRepresentation">
      <RepresentationType subproxy="TetraVolumeRepresentation" text="Tetra Volume" />
      <SubProxy>
        <Proxy name="TetraVolumeRepresentation"
               proxygroup="representations"
               proxyname="TetraVolumeRepresentation" />
        <!-- Colouring (array, LookupTable, MapScalars, transform) as the surface... -->
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <!-- ...and the volume's opacity function and unit distance as "Volume". -->
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Tetra Volume">
            <Property name="Method" />
            <Property name="Integration" />
            <Property name="BlendMode" />
            <Property name="Shade" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="Tetra Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
