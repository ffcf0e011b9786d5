<EMOTIONDISPLAY time="0" duration="2" Hapiness="0.8"/>
