<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="SegmentedRayCastStudyReader" class="vtkSegmentedRayCastStudyReader"
                 label="SegmentedRayCast Study">
      <Documentation short_help="Reads a SegmentedRayCast study as pieces of slices.">
        The grey image with its label map, label names and vessel tubes, read through the
        SegmentedRayCast logic: output 0 is the image (arrays Image, Labels, vtkGhostType; one
        ghost slice each side of a rank's slab), output 1 the vessel tree as polylines.
      </Documentation>
      <OutputPort name="Image" index="0" />
      <OutputPort name="Tubes" index="1" />
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>A study file (.segrc: one option per line, as segrc_render takes them;
        "phantom ." for the phantom's folder), or the grey image (MetaImage, NRRD, NIfTI, GIPL,
        VTK).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="LabelFileName" command="SetLabelFileName"
                            number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Documentation>The label map (or a Slicer .seg.nrrd), optional.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="LabelNamesFileName" command="SetLabelNamesFileName"
                            number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Documentation>ITK-SNAP label descriptions, optional.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="TubeFileName" command="SetTubeFileName"
                            number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Documentation>Vessel tubes (.tre, .vtp, .vtk, .mrk.json), optional.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="AllowOutsidePaths" command="SetAllowOutsidePaths"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>Let a study file name files outside its own folder (absolute paths or
        paths through ".."), which are refused by default.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TubeReach" command="SetTubeReach" number_of_elements="1"
                            default_values="4">
        <DoubleRangeDomain name="range" min="0" max="100" />
        <Documentation>In parallel, each rank keeps only the tubes whose spheres, at this factor
        of their radii, reach its slices. Any factor draws the same picture; gated deep rays need
        it at least as large as the tube factor.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ReaderFactory extensions="segrc" file_description="SegmentedRayCast study" />
        <RepresentationType view="RenderView" type="Segmented Ray Cast" port="0" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="representations">
    <RepresentationProxy name="SegmentedRayCastRepresentation"
                         class="vtkSegmentedRayCastRepresentation"
                         processes="client|dataserver|renderserver"
                         si_class="vtkSIProxy">
      <Documentation>
        Ray casting only through the segmented objects of a SegmentedRayCast study (the study
        reader's image output), each rank rendering its slab and composing with the others.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
      </InputProperty>
      <IntVectorProperty name="Visibility" command="SetVisibility" default_values="1"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <IntVectorProperty name="SegmentedMode" label="Segmented Mode" command="SetMode"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Superficial" />
          <Entry value="1" text="Deep" />
          <Entry value="2" text="Block" />
        </EnumerationDomain>
        <Documentation>Superficial: a shell at each object's surface; deep: through each object
        from front to back; block: the whole image block.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SegmentedCompositing" label="Segmented Compositing"
                         command="SetCompositing" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Maximum intensity" />
          <Entry value="1" text="Minimum intensity" />
          <Entry value="2" text="Alpha" />
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="SegmentedSampling" label="Segmented Sampling"
                         command="SetSampling" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Stepped" />
          <Entry value="1" text="Exact" />
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="SegmentedDeepRays" label="Segmented Deep Rays"
                         command="SetDeepRays" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Span" />
          <Entry value="1" text="Gated" />
        </EnumerationDomain>
        <Documentation>Deep mode: span samples the whole front-to-back span of each pixel's
        object; gated only where the ray is inside the object grown by its margin.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LabelMargin" label="Label Margin (mm)"
                            command="SetLabelMargin" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10" />
        <Documentation>Dilation: added to every label sphere's radius.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TubeFactor" label="Tube Factor" command="SetTubeFactor"
                            number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0.5" max="4" />
        <Documentation>Dilation: multiplies every tube radius.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SegmentedWindow" label="Segmented Window" command="SetWindow"
                            number_of_elements="1" default_values="0">
        <Documentation>0 (the default): the data's window and level, as segrc_render computes
        them (the 1st..99th percentile of the intensities inside the drawn objects, over every
        rank's slices). Above 0: this window, with Segmented Level.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SegmentedLevel" label="Segmented Level" command="SetLevel"
                            number_of_elements="1" default_values="0">
        <Documentation>The level, used when Segmented Window is above 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DataWindow" command="GetDataWindow" information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>The data's window (what a Segmented Window of 0 uses).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DataLevel" command="GetDataLevel" information_only="1">
        <SimpleDoubleInformationHelper />
      </DoubleVectorProperty>
      <IntVectorProperty name="DepthCue" command="SetDepthCue" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <DoubleVectorProperty name="Tint" command="SetTint" number_of_elements="1"
                            default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>How strongly the grey takes each object's colour: 0 is grey, 1 the
          object's colour where the grey is as light as it; the grey's lightness is kept, so
          the brightest values are white.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="HiddenLabels" label="Hidden Labels" command="AddHiddenLabel"
                         clean_command="ClearHiddenLabels" repeat_command="1"
                         number_of_elements_per_command="1" number_of_elements="0"
                         default_values="" />
      <IntVectorProperty name="HiddenSubtrees" label="Hidden Subtrees (tube ids)"
                         command="AddHiddenSubtree" clean_command="ClearHiddenSubtrees"
                         repeat_command="1" number_of_elements_per_command="1"
                         number_of_elements="0" default_values="" />
    </RepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <RepresentationType subproxy="SegmentedRayCastRepresentation" text="Segmented Ray Cast" />
      <SubProxy>
        <Proxy name="SegmentedRayCastRepresentation" proxygroup="representations"
               proxyname="SegmentedRayCastRepresentation" />
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Segmented Ray Cast">
            <Property name="SegmentedMode" />
            <Property name="SegmentedCompositing" />
            <Property name="SegmentedSampling" />
            <Property name="SegmentedDeepRays" />
            <Property name="LabelMargin" />
            <Property name="TubeFactor" />
            <Property name="SegmentedWindow" />
            <Property name="SegmentedLevel" />
            <Property name="DataWindow" />
            <Property name="DataLevel" />
            <Property name="DepthCue" />
            <Property name="Tint" />
            <Property name="HiddenLabels" />
            <Property name="HiddenSubtrees" />
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
