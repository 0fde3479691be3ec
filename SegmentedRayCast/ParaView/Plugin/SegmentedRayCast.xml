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
        <Documentation>The grey image (MetaImage, NRRD, NIfTI, GIPL, VTK).</Documentation>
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
      <Hints>
        <ReaderFactory extensions="mha mhd" file_description="SegmentedRayCast study image" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
